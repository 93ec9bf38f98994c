// Plots against time of q, v, tau and lambda: one channel (a joint or a contact component)
// with its limits, a group (one contact's components, the floating base's six) or all; and
// the solver's convergence per iteration on log scales. Several solutions are overlaid: the
// first solid, the others dashed.
import uPlot from 'uplot';
import uPlotStyle from 'uplot/dist/uPlot.min.css';
import { solutionLabel } from './header.js';

const palette = ['#1565c0', '#c62828', '#2e7d32', '#6a1b9a', '#ef6c00', '#00838f', '#4e342e', '#ad1457'];
const plotHeight = 200;

function addStyle() {
  const style = document.createElement('style');
  style.textContent = uPlotStyle;
  document.head.append(style);
}

/// Two plots side by side: half the row less the panels' padding, border and gap.
function plotWidth(container) {
  return Math.max(320, Math.floor((container.clientWidth - 64) / 2) - 12);
}

/// Log-scale ticks as powers of ten: uPlot's default decimals round small ones to 0.
const powerOfTen = (u, values) => values.map((v) => (v === null ? '' : v.toExponential(0)));

/// uPlot wants columns; torq writes one row per knot.
function column(rows, index) {
  return rows.map((row) => row[index]);
}

/// A vertical line at the time shown, drawn after the series.
function timeCursor(getTime) {
  return (u) => {
    const x = u.valToPos(getTime(), 'x', true);
    const { ctx } = u;
    ctx.save();
    ctx.strokeStyle = '#455a64';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  };
}

function panel(container, title) {
  const box = document.createElement('div');
  box.className = 'plot';
  const heading = document.createElement('h3');
  const name = document.createElement('span');
  name.textContent = title;
  heading.append(name);
  box.append(heading);
  container.append(box);
  return { box, heading };
}

/// One trajectory quantity (q, v, tau or lambda) with a channel selector.
function trajectoryPlot(container, solutions, key, getTime) {
  const first = solutions[0].series[key];
  const { box, heading } = panel(container, first.title);
  const select = document.createElement('select');
  select.className = 'channel';
  select.add(new Option('all', 'all'));
  // A group (a contact's components, a floating base) is plotted like "all", for its channels.
  (first.groups || []).forEach((group, g) => select.add(new Option(`${group.label} (all)`, `group:${g}`)));
  first.labels.forEach((label, i) => select.add(new Option(label, String(i))));
  select.value = first.labels.length > 0 ? '0' : 'all';
  heading.append(select);
  const state = { uplot: null, key };

  const build = () => {
    if (state.uplot) state.uplot.destroy();
    const knots = first.values.length;
    const times = solutions[0].times.slice(0, knots);
    const data = [times];
    const series = [{ label: 't (s)' }];
    const several = select.value === 'all' || select.value.startsWith('group:');
    if (several) {
      const channels = select.value === 'all'
        ? first.labels.map((_, i) => i)
        : first.groups[Number(select.value.slice('group:'.length))].channels;
      channels.forEach((i, n) => {
        data.push(column(first.values, i));
        series.push({ label: first.labels[i], stroke: palette[n % palette.length], width: 1 });
      });
    } else {
      const channel = Number(select.value);
      solutions.forEach((solution, s) => {
        const values = solution.series[key].values;
        // Another solution on other knots is not comparable point by point: left out.
        if (values.length !== knots || channel >= solution.series[key].labels.length) return;
        data.push(column(values, channel));
        series.push({
          label: `${first.labels[channel]} #${s + 1}`,
          stroke: palette[s % palette.length],
          width: 1.5,
          dash: s === 0 ? undefined : [6, 4],
        });
      });
      for (const [bound, name] of [[first.lower, 'lower limit'], [first.upper, 'upper limit']]) {
        const limit = bound ? bound[channel] : null;
        if (limit === null || limit === undefined) continue;
        data.push(times.map(() => limit));
        series.push({ label: name, stroke: '#9e9e9e', width: 1, dash: [2, 3] });
      }
    }
    state.uplot = new uPlot(
      {
        width: plotWidth(container),
        height: plotHeight,
        series,
        scales: { x: { time: false } },
        axes: [{ label: 't (s)' }, { label: first.unit }],
        legend: { show: select.value !== 'all' },  // a legend of every joint is too long
        hooks: { draw: [timeCursor(getTime)] },
      },
      data,
      box,
    );
  };
  select.addEventListener('change', build);
  build();
  return state;
}

/// Objective or infeasibility per iteration, every solution overlaid, log scale.
function convergencePlot(container, solutions, key, title) {
  const { box } = panel(container, title);
  const length = Math.max(...solutions.map((s) => s.log.iteration.length));
  const iterations = Array.from({ length }, (_, i) => i);
  const data = [iterations];
  const series = [{ label: 'iteration' }];
  solutions.forEach((solution, s) => {
    const values = solution.log[key];
    // A log scale has no room for zero or negative values (an objective of 0): gaps.
    data.push(iterations.map((i) => (i < values.length && values[i] > 0 ? values[i] : null)));
    series.push({
      label: solutionLabel(solution, s),
      stroke: palette[s % palette.length],
      width: 1.5,
      dash: s === 0 ? undefined : [6, 4],
    });
  });
  const uplot = new uPlot(
    {
      width: plotWidth(container),
      height: plotHeight,
      series,
      scales: { x: { time: false }, y: { distr: 3 } },
      axes: [{ label: 'iteration' }, { label: title, values: powerOfTen, size: 60 }],
    },
    data,
    box,
  );
  return { uplot, key };
}

export function createPlots(container, solutions) {
  addStyle();
  let time = solutions[0].times[0];
  const getTime = () => time;
  const trajectories = ['q', 'v', 'tau', 'lambda']
    .filter((key) => solutions[0].series[key])
    .map((key) => trajectoryPlot(container, solutions, key, getTime));
  const convergence = [
    convergencePlot(container, solutions, 'infeasibility', 'infeasibility'),
    convergencePlot(container, solutions, 'objective', 'objective'),
  ];
  return {
    trajectories,
    convergence,
    setTime(t) {
      time = t;
      for (const plot of trajectories) plot.uplot.redraw(false, false);
    },
  };
}
