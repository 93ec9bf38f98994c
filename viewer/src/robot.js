// A robot drawn from its links' shapes (URDF boxes, cylinders, spheres, and STL or Collada
// meshes that torq embedded), each link placed at torq's pose for the time shown. A ghost is
// the same, translucent.
import * as THREE from 'three';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { knotAt, placeAt } from './pose_track.js';

function bytesOf(base64) {
  const text = atob(base64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i += 1) bytes[i] = text.charCodeAt(i);
  return bytes;
}

/// A mesh file torq embedded (STL or Collada) as an object in its link's frame, or null.
function meshObject(shape, material) {
  if (!shape.data) return null;  // not found by torq view, which said so
  const bytes = bytesOf(shape.data);
  let object;
  if (shape.format === 'stl') {
    // Normals from the triangles: STL files often store zero or stale facet normals.
    const geometry = new STLLoader().parse(bytes.buffer);
    geometry.computeVertexNormals();
    object = new THREE.Mesh(geometry, material);
  } else {
    object = new ColladaLoader().parse(new TextDecoder().decode(bytes), '').scene;
    // URDF meshes are in their link's frame, z up: undo the loader's turn of Z_UP files to
    // three's y up (and draw them in the link's colour, textures are not embedded).
    object.rotation.set(0, 0, 0);
    object.traverse((child) => {
      if (!child.isMesh) return;
      child.material = material;
      if (!child.geometry.attributes.normal) child.geometry.computeVertexNormals();
    });
  }
  const holder = new THREE.Group();
  holder.add(object);
  holder.scale.fromArray(shape.scale);
  return holder;
}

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
      return null;  // a mesh: see meshObject
  }
}

function materialOf(shape, ghost) {
  const [r, g, b, a] = shape.color;
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color(r, g, b),
    roughness: 0.7,
    metalness: 0.1,
    side: THREE.DoubleSide,  // meshes of URDFs do not always wind their triangles outwards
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
      const material = materialOf(shape, ghost);
      const object = geometry ? new THREE.Mesh(geometry, material) : meshObject(shape, material);
      if (!object) continue;
      object.position.fromArray(shape.position);
      object.quaternion.fromArray(shape.quaternion);
      node.add(object);
    }
    group.add(node);
    return node;
  });

  const setTime = (time) => {
    const at = knotAt(solution.times, time);
    links.forEach((node, i) => placeAt(node, solution.poses, 7 * i, at));
  };

  // The box around the robot at the start, to aim the camera and to set a ghost beside it;
  // taken once, so that asking for it moves nothing.
  setTime(solution.times[0]);
  group.updateMatrixWorld(true);
  const startBounds = new THREE.Box3().setFromObject(group);

  return { group, links, setTime, bounds: () => startBounds.clone() };
}
