// Meshes in the page of `torq view`, in Debian's headless Chromium: a URDF arm whose links
// are an STL tetrahedron and a Collada triangle, found through package:// beside the URDF,
// embedded by torq and drawn by the page, and moved by the scrub. Its robot, link and joint
// names carry HTML and script, which the page must show as text and never run.
//
// usage: node mesh_page_test.mjs TORQ WORK_DIR NODE_MODULES
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launchBrowser, openPage } from './browser.mjs';

const [torq, workRoot, nodeModules] = process.argv.slice(2);
const failures = [];
function check(condition, what) {
  console.log(`${condition ? 'ok  ' : 'FAIL'} meshes: ${what}`);
  if (!condition) failures.push(what);
}

const tetrahedron = [
  [[0, 0, 0], [0, 0.1, 0], [0.1, 0, 0]],
  [[0, 0, 0], [0.1, 0, 0], [0, 0, 0.1]],
  [[0, 0, 0], [0, 0, 0.1], [0, 0.1, 0]],
  [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]],
];
const stl = ['solid tetrahedron',
  ...tetrahedron.flatMap((facet) => ['facet normal 0 0 0', 'outer loop',
    ...facet.map((v) => `vertex ${v.join(' ')}`), 'endloop', 'endfacet']),
  'endsolid tetrahedron', ''].join('\n');

const collada = `<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="triangle"><mesh>
    <source id="positions">
      <float_array id="positions-array" count="9">0 0 0 0.2 0 0 0 0.2 0</float_array>
      <technique_common><accessor source="#positions-array" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common>
    </source>
    <vertices id="vertices"><input semantic="POSITION" source="#positions"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#vertices" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="triangle-node"><instance_geometry url="#triangle"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
`;

const hostile = '</script><img src=x onerror="window.__ran = 1">';
const xmlEscaped = (text) => text.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
const inertial = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>';
const urdf = `<robot name="mesh_arm${xmlEscaped(hostile)}"><link name="base"/>
  <link name="arm">${inertial}<visual><geometry>
    <mesh filename="package://mesh_arm/meshes/tetrahedron.stl" scale="3 3 3"/></geometry></visual></link>
  <link name="hand">${inertial}<visual><geometry>
    <mesh filename="package://mesh_arm/meshes/triangle.dae"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="wrist${xmlEscaped(hostile)}" type="revolute"><parent link="arm"/><child link="hand"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>`;

async function main() {
  const work = path.join(workRoot, 'meshes');
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(path.join(work, 'mesh_arm', 'urdf'), { recursive: true });
  fs.mkdirSync(path.join(work, 'mesh_arm', 'meshes'));
  fs.writeFileSync(path.join(work, 'mesh_arm', 'meshes', 'tetrahedron.stl'), stl);
  fs.writeFileSync(path.join(work, 'mesh_arm', 'meshes', 'triangle.dae'), collada);
  const urdfPath = path.join(work, 'mesh_arm', 'urdf', 'mesh_arm.urdf');
  fs.writeFileSync(urdfPath, urdf);
  const knots = 11;
  const q = Array.from({ length: knots }, (_, k) => [1.5 * k / (knots - 1), -k / (knots - 1)]);
  const solution = {
    task: 'mesh_arm', robot: { model: urdfPath, floating_base: false, locked_joints: {} },
    contacts: [], times: q.map((_, k) => 0.1 * k), q, v: q.map(() => [0, 0]),
    tau: q.slice(1).map(() => [0, 0]), lambda: q.slice(1).map(() => []),
  };
  const solutionPath = path.join(work, 'solution.json');
  fs.writeFileSync(solutionPath, JSON.stringify(solution));
  const html = path.join(work, 'meshes.html');
  execFileSync(torq, ['view', solutionPath, '--out', html], { stdio: ['ignore', 'ignore', 'inherit'] });

  const browser = await launchBrowser(nodeModules);
  try {
    const { page, errors, requests } = await openPage(browser, html);
    const drawn = await page.evaluate(() => {
      const robot = window.torqViewer.scene.getObjectByName('robot');
      const vertices = (name) => {
        let count = 0;
        robot.getObjectByName(name).traverse((child) => {
          if (child.isMesh) count += child.geometry.attributes.position.count;
        });
        return count;
      };
      return { arm: vertices('arm'), hand: vertices('hand') };
    });
    check(drawn.arm === 12, `the STL tetrahedron drawn (${drawn.arm} of 12 vertices)`);
    check(drawn.hand === 3, `the Collada triangle drawn (${drawn.hand} of 3 vertices)`);
    const canvas = page.locator('#scene canvas');
    const start = await canvas.screenshot({ path: path.join(work, 'start.png') });
    await page.evaluate(() => {
      const scrub = document.getElementById('scrub');
      scrub.value = scrub.max;
      scrub.dispatchEvent(new Event('input'));
    });
    const end = await canvas.screenshot({ path: path.join(work, 'end.png') });
    const hand = await page.evaluate(() => {
      const p = window.torqViewer.scene.getObjectByName('hand').position;
      return [p.x, p.y, p.z];
    });
    // torq's kinematics at the last knot: the wrist 0.3 m along the arm, turned 1.5 rad about y.
    const expected = [0.3 * Math.sin(1.5), 0, 0.5 + 0.3 * Math.cos(1.5)];
    const off = Math.hypot(...hand.map((x, i) => x - expected[i]));
    check(off < 1e-4, `the scrub puts the hand at torq's pose (off by ${off.toExponential(1)} m)`);
    check(!start.equals(end), 'the drawn meshes move');
    const names = await page.evaluate(() => ({
      ran: window.__ran,
      images: document.querySelectorAll('img').length,
      text: document.body.textContent,
      options: [...document.querySelectorAll('select.channel option')].map((o) => o.textContent),
    }));
    check(names.ran === undefined && names.images === 0, 'robot and joint names of HTML and script run nothing');
    check(names.text.includes(`mesh_arm${hostile}`), 'the robot name shows as text in the header');
    check(names.options.includes(`wrist${hostile}`), 'the joint name shows as text in the channel menus');
    check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);
    check(requests.length === 0, 'no network requests');
  } finally {
    await browser.close();
  }
  console.log(`${failures.length === 0 ? 'passed' : 'FAILED'}: meshes, screenshots in ${work}`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
