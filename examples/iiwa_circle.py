"""KUKA iiwa traces a circle with its end effector (tasks/iiwa_circle.yaml): both
formulations, and the end effector's path of each."""
import numpy as np

import torq
from formulations import arguments, figure, load_task, solve_both

args = arguments(__doc__)
task = load_task("iiwa_circle", args.rate)
solutions = solve_both(task, args.out)

model = task.model
data = torq.Data(model)
paths = {dynamics: np.array([torq.frame_placement(model, data, q, "iiwa_link_ee")[0]
                             for q in solution.q])
         for dynamics, solution in solutions.items()}
radius = np.linalg.norm(paths["inverse"][:, 1:] - [0.0, 0.8], axis=1)
print(f"end effector's distance from the circle's centre: {radius.min():.4f} to "
      f"{radius.max():.4f} m (radius 0.2)")

pyplot = figure(not args.no_plot)
if pyplot:
    for dynamics, path in paths.items():
        pyplot.plot(path[:, 1], path[:, 2], label=f"{dynamics} dynamics")
    pyplot.gca().set_aspect("equal")
    pyplot.xlabel("y (m)")
    pyplot.ylabel("z (m)")
    pyplot.legend()
    pyplot.savefig(args.out / "iiwa_circle.png")
    print(f"wrote {args.out / 'iiwa_circle.png'}")
