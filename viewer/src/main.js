// The page of `torq view`. torq embeds everything it draws as one JSON object (link shapes,
// link poses per knot, contact forces, stances, targets, trajectories, solver logs); this
// script only draws it and never computes kinematics.
import { buildHeader } from './header.js';
import { createScene } from './scene.js';
import { createRobot } from './robot.js';
import { createContacts } from './contacts.js';
import { createTargets } from './targets.js';
import { createTimeline } from './timeline.js';
import { createPlots } from './plots.js';

function readData() {
  return JSON.parse(document.getElementById('torq-data').textContent);
}

function main() {
  const data = readData();
  const solutions = data.solutions;
  const first = solutions[0];
  document.title = `torq view: ${solutions.map((s) => s.task).join(', ')}`;
  buildHeader(document.getElementById('header'), solutions);

  const timeline = createTimeline(document.getElementById('controls'), first.times);
  const plots = createPlots(document.getElementById('plots'), solutions);

  // Without WebGL the plots and the header still work; the scene says why it is missing.
  let scene = null;
  const robots = [];
  const overlays = [];
  try {
    scene = createScene(document.getElementById('scene'));
  } catch (error) {
    const message = document.createElement('p');
    message.className = 'message';
    message.textContent = `The 3-D view needs WebGL, which this browser did not provide (${error.message}).`;
    document.getElementById('scene').append(message);
  }
  if (scene) {
    solutions.forEach((solution, index) => {
      const ghost = index > 0;
      const robot = createRobot(solution, { ghost });
      scene.root.add(robot.group);
      robots.push(robot);
      if (!ghost) {
        const contacts = createContacts(solution);
        scene.root.add(contacts.group);
        overlays.push(contacts);
        const targets = createTargets(solution);
        scene.root.add(targets.group);
      }
    });
    scene.frame(robots[0].bounds());
    if (solutions.length > 1) addGhostPlacement(document.getElementById('controls'), robots, scene);
  }

  const show = (time) => {
    for (const robot of robots) robot.setTime(time);
    for (const overlay of overlays) overlay.setTime(time);
    plots.setTime(time);
    if (scene) scene.render();
  };
  timeline.onChange(show);
  timeline.setTime(first.times[0]);  // draws everything once, and sets the clock's text

  // For tests and for the console: the scene and the timeline, read-only in spirit.
  window.torqViewer = {
    data,
    scene: scene ? scene.scene : null,
    renderer: scene ? scene.renderer : null,
    camera: scene ? scene.camera : null,
    timeline,
    plots,
    robots,
    // Milliseconds from the start of navigation to a page ready to use (data read, scene and
    // plots built and drawn once).
    readyMs: performance.now(),
  };
}

/// The ghost (a second solution) drawn over the first, or beside it, to compare motions.
function addGhostPlacement(container, robots, scene) {
  const label = document.createElement('label');
  label.textContent = 'ghost ';
  const select = document.createElement('select');
  for (const option of ['over', 'beside']) select.add(new Option(option, option));
  select.addEventListener('change', () => {
    const box = robots[0].bounds();
    const width = box.max.y - box.min.y;
    robots.slice(1).forEach((robot, i) => {
      robot.group.position.y = select.value === 'beside' ? (i + 1) * (width + 0.3) : 0;
    });
    scene.render();
  });
  label.append(select);
  container.append(label);
}

main();
