// The 3-D scene: renderer, an orbiting camera, lights and the ground plane z = 0. torq's
// world has z up, so the camera does too. It renders on demand (a change of time or view),
// so a paused page costs nothing.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export function createScene(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  container.append(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe6ea);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  camera.up.set(0, 0, 1);
  camera.position.set(2.5, -2.5, 1.5);

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(3, -2, 5);
  scene.add(sun);

  const ground = new THREE.Mesh(
    new THREE.PlaneGeometry(20, 20),
    new THREE.MeshLambertMaterial({ color: 0xc8d0c0 }),
  );
  ground.name = 'ground';
  scene.add(ground);
  const grid = new THREE.GridHelper(20, 40, 0x888888, 0xaaaaaa);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the ground is x-y
  grid.position.z = 0.001;
  scene.add(grid);

  // Everything of the solutions hangs under one group, so tests can find it.
  const root = new THREE.Group();
  root.name = 'solutions';
  scene.add(root);

  const controls = new OrbitControls(camera, renderer.domElement);
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);

  const resize = () => {
    const width = container.clientWidth;
    const height = container.clientHeight;
    renderer.setSize(width, height);
    camera.aspect = width / Math.max(1, height);
    camera.updateProjectionMatrix();
    render();
  };
  window.addEventListener('resize', resize);
  resize();

  /// Points the camera at a bounding box, from a distance that shows all of it.
  const frame = (box) => {
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length();
    const distance = Math.max(1.5, 1.1 * size);
    camera.position.copy(centre).add(new THREE.Vector3(1, -1, 0.6).normalize().multiplyScalar(distance));
    controls.target.copy(centre);
    controls.update();
    render();
  };

  return { scene, root, camera, renderer, render, frame };
}
