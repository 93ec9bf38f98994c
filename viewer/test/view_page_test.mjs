// The page of `torq view` in a real browser (Debian's headless Chromium, driven by
// playwright-core): a coarse instance of a reference task is solved, viewed, and opened.
// Checks: no console error and no network request; every link of the robot in the scene,
// the task's targets and a friction pyramid per stance (from torq solve's solution file);
// the scrub moves the links to torq's poses; the robot drawn (pixels change when it is
// hidden, and between t = 0 and the knot where it is farthest from its start); the plots
// drawn with one point per knot; play at a chosen speed, pause, and a drag that orbits the
// camera; names from files shown as text, never run; and (TALOS) a
// 1000-knot page ready less than 1.5 s after a 25-knot one. Screenshots are kept in the work folder as test artifacts.
//
// usage: node view_page_test.mjs TORQ TASKS_DIR WORK_DIR NODE_MODULES TASK RATE
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launchBrowser, openPage } from './browser.mjs';

const [torq, tasksDir, workRoot, nodeModules, task, rate] = process.argv.slice(2);

const failures = [];
function check(condition, what) {
  console.log(`${condition ? 'ok  ' : 'FAIL'} ${task}: ${what}`);
  if (!condition) failures.push(what);
}

/// torq solve on the task at a coarse rate; a solve that ends unsolved (exit 4) still
/// writes its solution, which is all the page needs.
function solve(work, extra, name) {
  const text = fs.readFileSync(path.join(tasksDir, `${task}.yaml`), 'utf8');
  const coarse = path.join(work, `${task}.yaml`);
  fs.writeFileSync(coarse, text.replace(/^rate:.*$/m, `rate: ${rate}`));
  const out = path.join(work, name);
  try {
    execFileSync(torq, ['solve', coarse, '--out', out, '--max-iterations', '400', ...extra], {
      stdio: ['ignore', 'ignore', 'inherit'],
    });
  } catch (error) {
    if (error.status !== 4) throw error;
  }
  return path.join(out, 'solution.json');
}

function view(solutions, html) {
  execFileSync(torq, ['view', ...solutions, '--out', html], { stdio: ['ignore', 'ignore', 'inherit'] });
  return html;
}

/// The knot at which the robot's links are farthest from where they start.
function farthestKnot(solution) {
  const start = solution.poses[0];
  let best = 0;
  let bestDistance = -1;
  solution.poses.forEach((row, k) => {
    let distance = 0;
    for (let i = 0; i < row.length; i += 7)
      distance += Math.hypot(row[i] - start[i], row[i + 1] - start[i + 1], row[i + 2] - start[i + 2]);
    if (distance > bestDistance) {
      bestDistance = distance;
      best = k;
    }
  });
  return best;
}

async function scrubTo(page, time) {
  await page.evaluate((t) => {
    const scrub = document.getElementById('scrub');
    const { timeline } = window.torqViewer;
    scrub.value = String(Math.round((1000 * (t - timeline.start)) / (timeline.end - timeline.start)));
    scrub.dispatchEvent(new Event('input'));
  }, time);
}

/// Pixels that differ by more than a little between two PNG screenshots of equal size.
async function differingPixels(page, a, b) {
  return page.evaluate(async ([first, second]) => {
    const load = async (base64) => {
      const image = new Image();
      image.src = `data:image/png;base64,${base64}`;
      await image.decode();
      const canvas = document.createElement('canvas');
      canvas.width = image.width;
      canvas.height = image.height;
      const context = canvas.getContext('2d');
      context.drawImage(image, 0, 0);
      return context.getImageData(0, 0, image.width, image.height).data;
    };
    const [x, y] = [await load(first), await load(second)];
    let count = 0;
    for (let i = 0; i < x.length; i += 4)
      if (Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]) > 30) count += 1;
    return count;
  }, [a.toString('base64'), b.toString('base64')]);
}

async function checkPage(browser, html, work, solutionCount) {
  const { page, context, errors, requests } = await openPage(browser, html);
  const data = await page.evaluate(() => window.torqViewer.data);
  const solution = data.solutions[0];
  const knots = solution.times.length;
  check(data.solutions.length === solutionCount, `${solutionCount} solution(s) in the page`);

  const names = solution.links.map((link) => link.name);
  const found = await page.evaluate((linkNames) => {
    const robot = window.torqViewer.scene.getObjectByName('robot');
    return linkNames.filter((name) => robot.getObjectByName(name)?.userData.link === true).length;
  }, names);
  check(names.length > 0 && found === names.length, `all ${names.length} links in the scene (${found} found)`);
  if (solutionCount > 1) {
    const ghosts = await page.evaluate(() => window.torqViewer.robots.length);
    check(ghosts === solutionCount, 'a ghost robot per further solution');
  }

  // What torq solve wrote of the task: its targets, and a friction pyramid per stance.
  const overlays = await page.evaluate(() => {
    const { scene } = window.torqViewer;
    let pyramids = 0;
    let soles = 0;
    scene.getObjectByName('contacts').traverse((o) => {
      if (o.name.startsWith('pyramid:')) pyramids += 1;
      if (o.name.startsWith('sole:')) soles += 1;
    });
    return { targets: scene.getObjectByName('targets').children.length, pyramids, soles };
  });
  const stances = solution.contacts.reduce((n, c) => n + c.stances.length, 0);
  const surfaceStances = solution.contacts.reduce((n, c) => n + (c.type === 'surface' ? c.stances.length : 0), 0);
  check(overlays.pyramids === stances && (task !== 'anymal_jump' || stances === 8),
        `a friction pyramid per stance (${overlays.pyramids} of ${stances})`);
  check(overlays.soles === surfaceStances && (task !== 'talos_jump' || surfaceStances === 4),
        `a sole per stance of a surface contact (${overlays.soles} of ${surfaceStances})`);
  check((solution.targets.length > 0) === (overlays.targets > 0) && (task !== 'iiwa_circle' || overlays.targets > 0),
        `the task's targets drawn (${overlays.targets} objects)`);

  const canvas = page.locator('#scene canvas');
  const atStart = await canvas.screenshot({ path: path.join(work, 'start.png') });
  const knot = farthestKnot(solution);
  await scrubTo(page, solution.times[knot]);
  const moved = await page.evaluate(([linkNames, k]) => {
    const { data: d, scene } = window.torqViewer;
    const robot = scene.getObjectByName('robot');
    const row = d.solutions[0].poses[k];
    let worst = 0;
    linkNames.forEach((name, i) => {
      const p = robot.getObjectByName(name).position;
      worst = Math.max(worst, Math.hypot(p.x - row[7 * i], p.y - row[7 * i + 1], p.z - row[7 * i + 2]));
    });
    return worst;
  }, [names, knot]);
  check(knot > 0 && moved < 1e-3, `scrub to knot ${knot} puts every link at torq's pose (off by ${moved.toExponential(1)} m)`);
  const atFarthest = await canvas.screenshot({ path: path.join(work, 'farthest.png') });
  const changed = await differingPixels(page, atStart, atFarthest);
  check(changed > 200, `the drawn robot moves (${changed} pixels change)`);
  await page.evaluate(() => {
    window.torqViewer.scene.getObjectByName('robot').visible = false;
    window.torqViewer.timeline.setTime(window.torqViewer.timeline.time());
  });
  const hidden = await canvas.screenshot();
  const robotPixels = await differingPixels(page, atFarthest, hidden);
  check(robotPixels > 200, `the robot is drawn (${robotPixels} pixels are the robot's)`);
  await page.evaluate(() => {
    window.torqViewer.scene.getObjectByName('robot').visible = true;
    window.torqViewer.timeline.setTime(window.torqViewer.timeline.time());
  });

  const plots = await page.evaluate(() => {
    const { plots } = window.torqViewer;
    const drawn = (u) => {
      const c = u.ctx.canvas;
      const pixels = u.ctx.getImageData(0, 0, c.width, c.height).data;
      let ink = 0;
      for (let i = 3; i < pixels.length; i += 4) if (pixels[i] > 0) ink += 1;
      return ink;
    };
    return {
      canvases: document.querySelectorAll('#plots canvas').length,
      trajectories: plots.trajectories.map((p) => ({ key: p.key, points: p.uplot.data[0].length, ink: drawn(p.uplot) })),
      convergence: plots.convergence.map((p) => ({ key: p.key, points: p.uplot.data[0].length, ink: drawn(p.uplot) })),
    };
  });
  check(plots.canvases === 6, `6 plot canvases (${plots.canvases})`);
  for (const p of plots.trajectories) {
    const expected = p.key === 'q' || p.key === 'v' ? knots : knots - 1;
    check(p.points === expected, `plot ${p.key}: ${p.points} points, ${expected} expected`);
    check(p.ink > 1000, `plot ${p.key} drawn`);
  }
  const iterations = Math.max(...data.solutions.map((s) => s.log.iteration.length));
  for (const p of plots.convergence)
    check(p.points === iterations && p.ink > 1000, `plot of ${p.key}: ${p.points} iterations, ${iterations} expected`);

  // A contact chosen in the force plot's menu plots all its components.
  if (solution.contacts.length > 0) {
    const shown = await page.evaluate(() => {
      const select = document.querySelectorAll('select.channel')[3];
      select.value = 'group:0';
      select.dispatchEvent(new Event('change'));
      return window.torqViewer.plots.trajectories[3].uplot.series.length - 1;
    });
    const expected = solution.contacts[0].type === 'point' ? 3 : 6;
    check(shown === expected, `the first contact's ${expected} force components plotted together (${shown})`);
  }

  // Play runs the clock at the chosen speed, pause stops it; a drag orbits the camera.
  await page.selectOption('#speed', '0.5');
  await page.evaluate(() => window.torqViewer.timeline.setTime(window.torqViewer.timeline.start));
  const started = await page.evaluate(() => {
    document.getElementById('play').click();
    return performance.now();
  });
  await page.waitForTimeout(800);
  const { played, elapsed } = await page.evaluate((t0) => {
    document.getElementById('play').click();
    return { played: window.torqViewer.timeline.time(), elapsed: (performance.now() - t0) / 1000 };
  }, started);
  await page.waitForTimeout(300);
  const paused = await page.evaluate(() => window.torqViewer.timeline.time());
  // The clock runs on wall time from the click on play to the click on pause.
  check(Math.abs(played - 0.5 * elapsed) < 0.02,
        `play at 0.5x runs the clock (${played.toFixed(3)} s of trajectory in ${elapsed.toFixed(3)} s)`);
  check(paused === played, 'pause stops it');
  const cameraAt = () => page.evaluate(() => window.torqViewer.camera.position.toArray());
  const before = await cameraAt();
  const box = await canvas.boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 200, box.y + box.height / 2 + 50, { steps: 5 });
  await page.mouse.up();
  const after = await cameraAt();
  check(Math.hypot(...after.map((x, i) => x - before[i])) > 0.1, 'a drag orbits the camera');

  await page.screenshot({ path: path.join(work, 'page.png'), fullPage: true });
  check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? `: ${requests.join(' ')}` : ''}`);
  await context.close();
}

/// Names from files are text: a task name of HTML and script runs nothing and shows as is.
async function checkNamesAreText(browser, solutionPath, work) {
  const hostile = '</script><script>window.__ran = 1</script><img src=x onerror="window.__ran = 2">';
  const solution = JSON.parse(fs.readFileSync(solutionPath, 'utf8'));
  solution.task = hostile;
  const hostileSolution = path.join(work, 'hostile.json');
  fs.writeFileSync(hostileSolution, JSON.stringify(solution));
  const html = view([hostileSolution], path.join(work, 'hostile.html'));
  const { page, context, errors } = await openPage(browser, html);
  const result = await page.evaluate(() => ({
    ran: window.__ran,
    images: document.querySelectorAll('img').length,
    header: document.getElementById('header').textContent,
  }));
  check(result.ran === undefined && result.images === 0, 'a task name of HTML and script runs nothing');
  check(result.header.includes(hostile), 'and the header shows it as text');
  check(errors.length === 0, `no console errors there${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  await context.close();
}

/// A solution of `knots` knots made from a coarse one by linear interpolation (a stand-in of
/// the same size as a fine solve, which would take minutes): the page must load it in 2 s.
async function checkLargeSolutionLoadsFast(browser, solutionPath, work, knots) {
  const coarse = JSON.parse(fs.readFileSync(solutionPath, 'utf8'));
  const end = coarse.times[coarse.times.length - 1];
  const resample = (rows, count) => Array.from({ length: count }, (_, k) => {
    const x = (k * (rows.length - 1)) / (count - 1);
    const i = Math.min(Math.floor(x), rows.length - 2);
    const s = x - i;
    return rows[i].map((a, j) => a + s * (rows[i + 1][j] - a));
  });
  const large = { ...coarse };
  large.times = Array.from({ length: knots }, (_, k) => (k * end) / (knots - 1));
  large.time_step = end / (knots - 1);
  for (const key of ['q', 'v']) large[key] = resample(coarse[key], knots);
  for (const key of ['tau', 'lambda']) large[key] = resample(coarse[key], knots - 1);
  // Stances and targets are on the coarse knots: left out of this size test.
  large.targets = [];
  large.contacts = coarse.contacts.map(({ stances, ...contact }) => contact);
  const largePath = path.join(work, 'large.json');
  fs.writeFileSync(largePath, JSON.stringify(large));
  const html = view([largePath], path.join(work, 'large.html'));
  const readyMs = async (file) => {
    const { page, context, errors } = await openPage(browser, file);
    const ready = await page.evaluate(() => window.torqViewer.readyMs);
    await context.close();
    check(errors.length === 0, `no console errors in ${path.basename(file)}${errors.length ? `: ${errors.join(' | ')}` : ''}`);
    return ready;
  };
  // Best of three of each: this machine's cores are shared, and one slow start says little.
  const best = async (file) => Math.min(await readyMs(file), await readyMs(file), await readyMs(file));
  const small = await best(path.join(work, 'one.html'));
  const ready = await best(html);
  const size = (fs.statSync(html).size / 1e6).toFixed(1);
  // Headless Chromium draws WebGL in software (SwiftShader), whose start and first frame
  // alone take about a second on this 2-core machine whatever the size: the check is on what
  // the knots add, the whole time is printed.
  console.log(`info ${task}: ready after ${(ready / 1000).toFixed(2)} s with ${knots} knots (${size} MB), ` +
              `${(small / 1000).toFixed(2)} s with ${coarse.times.length}`);
  check(ready - small < 1500, `${knots} knots add ${((ready - small) / 1000).toFixed(2)} s to the page's start (under 1.5 s)`);
}

async function main() {
  const work = path.join(workRoot, task);
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const first = solve(work, ['--dynamics', 'inverse'], 'inverse');
  const second = solve(work, ['--dynamics', 'inverse', '--hessian', 'limited-memory'], 'limited-memory');
  const browser = await launchBrowser(nodeModules);
  try {
    await checkPage(browser, view([first], path.join(work, 'one.html')), work, 1);
    await checkPage(browser, view([first, second], path.join(work, 'two.html')), work, 2);
    await checkNamesAreText(browser, first, work);
    if (task === 'talos_jump') await checkLargeSolutionLoadsFast(browser, first, work, 1000);
  } finally {
    await browser.close();
  }
  console.log(`${failures.length === 0 ? 'passed' : 'FAILED'}: ${task}, screenshots in ${work}`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
