"""TALOS jumps in place (tasks/talos_jump.yaml): both formulations, and the centre of mass
over time."""
import numpy as np

import torq
from formulations import arguments, figure, load_task, solve_both

args = arguments(__doc__)
task = load_task("talos_jump", args.rate)
solutions = solve_both(task, args.out)

model = task.model
data = torq.Data(model)
heights = {dynamics: np.array([torq.center_of_mass(model, data, q)[2] for q in solution.q])
           for dynamics, solution in solutions.items()}
for dynamics, height in heights.items():
    print(f"{dynamics}: centre of mass at {height.min():.3f} to {height.max():.3f} m")

pyplot = figure(not args.no_plot)
if pyplot:
    for dynamics, solution in solutions.items():
        pyplot.plot(solution.times, heights[dynamics], label=f"{dynamics} dynamics")
    pyplot.xlabel("time (s)")
    pyplot.ylabel("centre of mass height (m)")
    pyplot.legend()
    pyplot.savefig(args.out / "talos_jump.png")
    print(f"wrote {args.out / 'talos_jump.png'}")
