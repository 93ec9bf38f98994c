"""Solves a reference task with inverse and with forward dynamics defects, everything else
equal, and prints the two side by side (what `torq compare` does for two solution files).
The task scripts beside this file use it; run one of them, e.g.

    PYTHONPATH=build/python python3 examples/iiwa_circle.py --rate 50
"""
import argparse
import pathlib

import numpy as np

import torq

TASKS_DIR = pathlib.Path(__file__).resolve().parents[1] / "tasks"


def arguments(description):
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--rate", type=float, help="knots per second (default: the task's)")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."),
                        help="where to write the solution files and the figure")
    parser.add_argument("--no-plot", action="store_true", help="no figure, even with matplotlib")
    return parser.parse_args()


def load_task(name, rate=None):
    """tasks/NAME.yaml, at another rate when one is given (a dict with the file's keys)."""
    path = TASKS_DIR / f"{name}.yaml"
    if rate is None:
        return torq.Task.from_file(str(path))
    import yaml  # only for the rate change: the task file's keys as a dict

    task = yaml.safe_load(path.read_text())
    task["rate"] = rate
    return torq.Task.from_dict(task, base_directory=str(TASKS_DIR))


def solve_both(task, out):
    """{"inverse": Solution, "forward": Solution}, each saved as OUT/NAME-DYNAMICS.json."""
    out.mkdir(parents=True, exist_ok=True)
    solutions = {}
    for dynamics in ("inverse", "forward"):
        print(f"{task.name}: {task.num_knots} knots, {dynamics} dynamics ...", flush=True)
        solution = torq.solve(task, dynamics=dynamics)
        solution.save(str(out / f"{task.name}-{dynamics}.json"))
        solutions[dynamics] = solution
    print(f"{'':24}{'inverse':>14}{'forward':>14}")
    for label, field in (("status", "status"), ("iterations", "iterations"),
                         ("solve time (s)", "solve_time_s"), ("objective", "objective"),
                         ("max dynamics defect", "max_dynamics_defect")):
        values = [getattr(solutions[d], field) for d in ("inverse", "forward")]
        cells = [f"{v:>14.4g}" if isinstance(v, float) else f"{v!s:>14}" for v in values]
        print(f"{label:24}{''.join(cells)}")
    difference = np.abs(solutions["inverse"].q - solutions["forward"].q).max()
    print(f"largest difference in q between the two: {difference:.3g}")
    return solutions


def figure(enabled):
    """matplotlib's pyplot, or None when it is not installed or not wanted."""
    if not enabled:
        return None
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as pyplot
    except ImportError:
        print("(matplotlib is not installed: no figure)")
        return None
    return pyplot
