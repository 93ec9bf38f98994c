// The header: one row per solution with its task, formulation, solver, status, iterations
// and time. Every value is set as text, never as HTML: names come from user files.

const columns = [
  ['#', (s, i) => String(i + 1)],
  ['task', (s) => s.task],
  ['robot', (s) => s.robot],
  ['formulation', (s) => `${s.dynamics} dynamics`],
  ['solver', (s) => `Ipopt, ${s.hessian} Hessian`],
  ['status', (s) => s.status],
  ['iterations', (s) => (s.iterations === null ? '-' : String(s.iterations))],
  ['solve time', (s) => (s.solve_time_s === null ? '-' : `${Number(s.solve_time_s).toFixed(3)} s`)],
  ['violation', (s) => (s.constraint_violation === null ? '-' : Number(s.constraint_violation).toExponential(1))],
  ['knots', (s) => String(s.times.length)],
  ['file', (s) => s.file],
];

/// How plots and menus name a solution: its number, task and solver choices.
export function solutionLabel(solution, index) {
  return `#${index + 1} ${solution.task} (${solution.dynamics}, ${solution.hessian})`;
}

export function buildHeader(container, solutions) {
  const table = document.createElement('table');
  const head = table.createTHead().insertRow();
  for (const [name] of columns) {
    const cell = document.createElement('th');
    cell.textContent = name;
    head.append(cell);
  }
  const body = table.createTBody();
  solutions.forEach((solution, index) => {
    const row = body.insertRow();
    row.title = index === 0 ? 'drawn solid' : 'drawn as a ghost';
    for (const [, value] of columns) row.insertCell().textContent = value(solution, index);
  });
  container.append(table);
}
