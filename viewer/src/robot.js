// A robot drawn from its links' primitive shapes (URDF boxes, cylinders and spheres), each
// link placed at torq's pose for the time shown. A ghost is the same, translucent.
import * as THREE from 'three';
import { knotAt, placeAt } from './pose_track.js';

function geometryOf(shape) {
  switch (shape.type) {
    case 'box':
      return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'cylinder': {
      // three's cylinder runs along y, URDF's along z.
      const geometry = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24);
      geometry.rotateX(Math.PI / 2);
      return geometry;
    }
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 24, 16);
    default:
      return null;  // meshes are not drawn yet (see the README)
  }
}

function materialOf(shape, ghost) {
  const [r, g, b, a] = shape.color;
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color(r, g, b),
    roughness: 0.7,
    metalness: 0.1,
    transparent: ghost || a < 1,
    opacity: ghost ? 0.35 : a,
    depthWrite: !ghost,
  });
}

export function createRobot(solution, { ghost }) {
  const group = new THREE.Group();
  group.name = ghost ? `ghost:${solution.file}` : 'robot';
  const links = solution.links.map((link) => {
    const node = new THREE.Group();
    node.name = link.name;
    node.userData.link = true;
    for (const shape of link.shapes) {
      const geometry = geometryOf(shape);
      if (!geometry) continue;
      const mesh = new THREE.Mesh(geometry, materialOf(shape, ghost));
      mesh.position.fromArray(shape.position);
      mesh.quaternion.fromArray(shape.quaternion);
      node.add(mesh);
    }
    group.add(node);
    return node;
  });

  const setTime = (time) => {
    const at = knotAt(solution.times, time);
    links.forEach((node, i) => placeAt(node, solution.poses, 7 * i, at));
  };

  /// The box around the robot at the start, to aim the camera.
  const bounds = () => {
    setTime(solution.times[0]);
    group.updateMatrixWorld(true);
    return new THREE.Box3().setFromObject(group);
  };

  return { group, links, setTime, bounds };
}
