// The task's position targets: a marker at each, and the path through a frame's targets
// (the iiwa's circle) as a line.
import * as THREE from 'three';

export function createTargets(solution) {
  const group = new THREE.Group();
  group.name = 'targets';
  const marker = new THREE.SphereGeometry(0.012, 12, 8);
  const material = new THREE.MeshBasicMaterial({ color: 0x2e7d32 });
  for (const target of solution.targets) {
    const points = target.positions.map((p) => new THREE.Vector3().fromArray(p));
    // A long list of targets is a path: a line reads better than hundreds of markers.
    if (points.length > 20) {
      const line = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints(points),
        new THREE.LineBasicMaterial({ color: 0x2e7d32 }),
      );
      line.name = `target:${target.frame}`;
      group.add(line);
      continue;
    }
    for (const point of points) {
      const mesh = new THREE.Mesh(marker, material);
      mesh.name = `target:${target.frame}`;
      mesh.position.copy(point);
      group.add(mesh);
    }
  }
  return { group };
}
