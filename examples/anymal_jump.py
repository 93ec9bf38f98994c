"""ANYmal B jumps in place (tasks/anymal_jump.yaml): both formulations, the base height and
the feet's vertical forces over time."""
import numpy as np

from formulations import arguments, figure, load_task, solve_both

args = arguments(__doc__)
task = load_task("anymal_jump", args.rate)
solutions = solve_both(task, args.out)

for dynamics, solution in solutions.items():
    print(f"{dynamics}: base height {solution.q[:, 2].min():.3f} to {solution.q[:, 2].max():.3f} m")

pyplot = figure(not args.no_plot)
if pyplot:
    figure_, (height, force) = pyplot.subplots(2, sharex=True)
    for dynamics, solution in solutions.items():
        height.plot(solution.times, solution.q[:, 2], label=f"{dynamics} dynamics")
        vertical = solution.lambda_[:, 2::3].sum(axis=1)  # point contacts: [fx, fy, fz] each
        force.plot(solution.times[:-1], vertical, label=f"{dynamics} dynamics")
    height.set_ylabel("base height (m)")
    force.set_ylabel("sum of the feet's fz (N)")
    force.set_xlabel("time (s)")
    height.legend()
    figure_.savefig(args.out / "anymal_jump.png")
    print(f"wrote {args.out / 'anymal_jump.png'}")
