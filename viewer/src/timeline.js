// Play, pause, scrub and speed. Time runs in seconds of the trajectory; listeners get the
// time to show whenever it changes.

const speeds = [0.1, 0.25, 0.5, 1, 2];
const scrubSteps = 1000;

export function createTimeline(container, times) {
  const start = times[0];
  const end = times[times.length - 1];
  const listeners = [];
  let time = start;
  let playing = false;
  let speed = 1;
  let lastFrame = 0;  // performance.now() of the clock's last advance

  const play = document.createElement('button');
  play.id = 'play';
  play.textContent = 'play';
  const scrub = document.createElement('input');
  scrub.id = 'scrub';
  scrub.type = 'range';
  scrub.min = 0;
  scrub.max = scrubSteps;
  scrub.value = 0;
  const clock = document.createElement('span');
  clock.id = 'clock';
  const speedSelect = document.createElement('select');
  speedSelect.id = 'speed';
  for (const s of speeds) speedSelect.add(new Option(`${s}x`, String(s), s === 1, s === 1));
  const hint = document.createElement('span');
  hint.className = 'hint';
  hint.textContent = 'drag: orbit, wheel: zoom, right drag: pan';
  container.append(play, scrub, clock, speedSelect, hint);

  const setTime = (t) => {
    time = Math.min(end, Math.max(start, t));
    scrub.value = String(Math.round((scrubSteps * (time - start)) / (end - start || 1)));
    clock.textContent = `${time.toFixed(3)} s / ${end.toFixed(3)} s`;
    for (const listener of listeners) listener(time);
  };

  // The clock advances by the wall time since the last advance, so a slow frame rate shows
  // fewer frames, not a slower motion.
  const advance = (now) => {
    // A frame's timestamp may precede the click that started the clock: never run back.
    let next = time + (speed * Math.max(0, now - lastFrame)) / 1000;
    if (next > end) next = start;  // loop
    lastFrame = Math.max(lastFrame, now);
    setTime(next);
  };
  const tick = (now) => {
    if (!playing) return;
    advance(now);
    requestAnimationFrame(tick);
  };
  const setPlaying = (value) => {
    if (playing && !value) advance(performance.now());  // stop where the clock is now
    if (!playing && value) lastFrame = performance.now();
    playing = value;
    play.textContent = playing ? 'pause' : 'play';
    if (playing) requestAnimationFrame(tick);
  };

  play.addEventListener('click', () => setPlaying(!playing));
  scrub.addEventListener('input', () => {
    setPlaying(false);
    setTime(start + ((end - start) * Number(scrub.value)) / scrubSteps);
  });
  speedSelect.addEventListener('change', () => {
    speed = Number(speedSelect.value);
  });

  return {
    onChange: (listener) => listeners.push(listener),
    setTime,
    time: () => time,
    setPlaying,
    start,
    end,
  };
}
