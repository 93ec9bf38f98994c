"""Tasks solved from Python: the same solution as `torq solve`, callbacks that stop the solve,
the GIL released while Ipopt works, and solution files written and read back."""
import json
import threading
import time

import numpy as np
import pytest

import torq
from conftest import coarse_task_file, run_cli

IIWA_RATE = 10  # 21 knots: a second's solve


@pytest.fixture
def iiwa_task_file(tmp_path):
    return coarse_task_file("iiwa_circle", IIWA_RATE, tmp_path)


def test_coarse_tasks_equal_torq_solve(tmp_path):
    for name, rate, dynamics, solver in (("iiwa_circle", IIWA_RATE, "inverse", "ipopt"),
                                         ("anymal_jump", 10, "forward", "ipopt"),
                                         ("iiwa_circle", IIWA_RATE, "forward", "torq")):
        path = coarse_task_file(name, rate, tmp_path)
        out = tmp_path / f"{name}-{solver}-cli"
        run_cli("solve", path, "--dynamics", dynamics, "--solver", solver, "--quiet", "--out", out)
        expected = json.loads((out / "solution.json").read_text())

        solution = torq.solve(torq.Task.from_file(str(path)), dynamics=dynamics, solver=solver)
        assert solution.status == expected["status"] == "solved"
        assert expected["solver"] == solver
        assert solution.iterations == expected["iterations"]
        assert solution.dynamics == dynamics
        np.testing.assert_array_equal(solution.times, expected["times"])
        for name_in_file, value in (("q", solution.q), ("v", solution.v),
                                    ("tau", solution.tau), ("lambda", solution.lambda_)):
            expected_rows = np.array(expected[name_in_file], dtype=float)
            np.testing.assert_allclose(value, expected_rows.reshape(value.shape), rtol=0,
                                       atol=1e-12, err_msg=name_in_file)
        assert solution.objective == pytest.approx(expected["objective"], rel=1e-12)
        assert len(solution.log["iteration"]) == len(expected["log"])


def test_solution_file_round_trip(iiwa_task_file, tmp_path):
    solution = torq.solve(torq.Task.from_file(str(iiwa_task_file)))
    path = tmp_path / "solution.json"
    solution.save(str(path))
    loaded = torq.Solution.load(str(path))
    for field in ("status", "iterations", "objective", "task", "dynamics", "hessian",
                  "joint_names", "contact_frames", "time_step"):
        assert getattr(loaded, field) == getattr(solution, field), field
    np.testing.assert_array_equal(loaded.q, solution.q)
    np.testing.assert_array_equal(loaded.tau, solution.tau)
    assert loaded.q.shape == (21, 7) and loaded.lambda_.shape == (20, 0)
    assert not loaded.q.flags.writeable
    # The file is one the command line reads too.
    run_cli("view", path, "--out", tmp_path / "page.html")


def test_task_from_dict_equals_the_file(iiwa_task_file):
    task = {"name": "iiwa_circle", "robot": {"model": "iiwa14"}, "duration": 2.0,
            "rate": IIWA_RATE,
            "nominal": {"configuration": np.array([0.0, 0.0, 0.0, -1.34, 0.0, 0.8, 0.0])},
            "targets": [{"frame": "iiwa_link_ee", "at": "all",
                         "circle": {"center": [0.5, 0.0, 0.8], "radius": 0.2,
                                    "axes": [[0, 1, 0], [0, 0, 1]]}}],
            "solver": {"dynamics": "inverse", "hessian": "exact", "tolerance": 1e-6}}
    from_dict = torq.solve(torq.Task.from_dict(task))
    from_file = torq.solve(torq.Task.from_file(str(iiwa_task_file)))
    assert from_dict.iterations == from_file.iterations
    np.testing.assert_array_equal(from_dict.q, from_file.q)


def test_callback_returning_false_stops_with_user_stop(iiwa_task_file):
    task = torq.Task.from_file(str(iiwa_task_file))
    seen = []

    def stop_after_three(record):
        seen.append(record.iteration)
        return record.iteration < 3

    solution = torq.solve(task, callback=stop_after_three)
    assert solution.status == "user_stop"
    assert seen == [0, 1, 2, 3]
    assert solution.iterations == 3


def test_callback_exception_stops_the_solve_and_is_raised(iiwa_task_file):
    task = torq.Task.from_file(str(iiwa_task_file))

    def fail(record):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        torq.solve(task, callback=fail)


def test_the_gil_is_released_while_solving(tmp_path):
    # A heavier solve (anymal_jump at 10 Hz, hundreds of ms): a Python thread keeps running
    # beside it only if the solve lets go of the GIL.
    task = torq.Task.from_file(str(coarse_task_file("anymal_jump", 10, tmp_path)))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    solution = None

    def solve():
        nonlocal solution
        solution = torq.solve(task)
        done.set()

    counter = threading.Thread(target=count)
    counter.start()
    start = time.perf_counter()
    solve()
    elapsed = time.perf_counter() - start
    counter.join()
    assert solution.status == "solved"
    # At 1 ms a tick the counter gets in far more than once per iteration when the GIL is
    # free; held through the solve, it would tick at most once per callback.
    during = [t for t in ticks if start < t < start + elapsed]
    assert len(during) > 2 * solution.iterations, (len(during), solution.iterations, elapsed)


def test_ctrl_c_interrupts_the_solve(tmp_path):
    # Ctrl-C arrives as a signal that Python handles in its main thread; the solve looks for
    # it at every iteration and raises KeyboardInterrupt then, not once Ipopt has finished.
    import _thread

    task = torq.Task.from_file(str(coarse_task_file("anymal_jump", 10, tmp_path)))
    full = torq.solve(task)
    seen = []
    timer = threading.Timer(0.2 * full.solve_time_s, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        torq.solve(task, callback=lambda record: seen.append(record.iteration))
    timer.join()
    assert full.status == "solved" and len(seen) < full.iterations, (len(seen), full.iterations)


def test_initial_guess_equals_torq_solve_initial_guess(iiwa_task_file, tmp_path):
    task = torq.Task.from_file(str(iiwa_task_file))
    # A solve stopped after three iterations is the starting point.
    partial = torq.solve(task, max_iterations=3)
    assert partial.status == "iteration_limit"
    guess_file = tmp_path / "guess.json"
    partial.save(str(guess_file))
    out = tmp_path / "cli"
    run_cli("solve", iiwa_task_file, "--initial-guess", guess_file, "--quiet", "--out", out)
    expected = json.loads((out / "solution.json").read_text())

    from_nominal = torq.solve(task)
    for guess in (guess_file, str(guess_file), partial, torq.Solution.load(str(guess_file))):
        solution = torq.solve(task, initial_guess=guess)
        assert solution.status == expected["status"] == "solved"
        assert solution.iterations == expected["iterations"]
        np.testing.assert_allclose(solution.q, np.array(expected["q"]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(solution.tau, np.array(expected["tau"]), rtol=0, atol=1e-12)
        first = solution.log["infeasibility"][0]
        assert first == pytest.approx(expected["log"][0]["infeasibility"], rel=1e-12)
        # The guess is used: the first iterate is the partial solve's, not the nominal one.
        assert first < 0.1 * from_nominal.log["infeasibility"][0]


def test_initial_guess_of_another_task_or_type_raises(iiwa_task_file, tmp_path):
    task = torq.Task.from_file(str(iiwa_task_file))
    other = torq.Task.from_file(str(coarse_task_file("iiwa_circle", 5, tmp_path)))
    coarser = torq.solve(other, max_iterations=1)
    with pytest.raises(ValueError, match=r"initial_guess: q: expected 21 rows \(the task has 21"):
        torq.solve(task, initial_guess=coarser)
    coarser.save(str(tmp_path / "coarse.json"))
    with pytest.raises(ValueError, match=r"coarse.json: q: expected 21 rows"):
        torq.solve(task, initial_guess=tmp_path / "coarse.json")
    with pytest.raises(FileNotFoundError, match="missing.json"):
        torq.solve(task, initial_guess=tmp_path / "missing.json")
    with pytest.raises(TypeError, match="initial_guess: expected a torq.Solution or the path"):
        torq.solve(task, initial_guess=np.zeros(3))


def test_initial_guess_with_multipliers_is_a_warm_start_as_in_torq_solve(iiwa_task_file, tmp_path):
    task = torq.Task.from_file(str(iiwa_task_file))
    for solver in ("ipopt", "torq"):
        cold = torq.solve(task, solver=solver)
        assert cold.status == "solved"
        cold_file = tmp_path / (solver + ".json")
        cold.save(str(cold_file))
        assert "multipliers" in json.loads(cold_file.read_text())
        out = tmp_path / ("cli-" + solver)
        run_cli("solve", iiwa_task_file, "--solver", solver, "--initial-guess", cold_file,
                "--quiet", "--out", out)
        expected = json.loads((out / "solution.json").read_text())
        for guess in (cold, cold_file):
            warm = torq.solve(task, solver=solver, initial_guess=guess)
            assert warm.status == expected["status"] == "solved"
            assert warm.iterations == expected["iterations"] <= 3 < cold.iterations
            np.testing.assert_allclose(warm.q, np.array(expected["q"]), rtol=0, atol=1e-12)


def test_threads_give_the_same_solution_and_a_bad_count_raises(iiwa_task_file):
    task = torq.Task.from_file(str(iiwa_task_file))
    one = torq.solve(task, solver="torq", threads=1)
    two = torq.solve(task, solver="torq", threads=2)
    assert one.status == two.status == "solved"
    assert one.iterations == two.iterations
    np.testing.assert_array_equal(one.q, two.q)  # bit for bit
    np.testing.assert_array_equal(one.tau, two.tau)
    with pytest.raises(ValueError, match="threads: expected 0 \\(one per core\\)"):
        torq.solve(task, threads=-1)


def test_torqs_method_with_a_limited_memory_hessian_equals_torq_solve(iiwa_task_file, tmp_path):
    out = tmp_path / "cli"
    run_cli("solve", iiwa_task_file, "--solver", "torq", "--hessian", "limited-memory",
            "--threads", "1", "--quiet", "--out", out)
    expected = json.loads((out / "solution.json").read_text())
    solution = torq.solve(torq.Task.from_file(str(iiwa_task_file)), solver="torq",
                          hessian="limited-memory", threads=1)
    assert solution.status == expected["status"] == "solved"
    assert solution.hessian == expected["hessian"] == "limited-memory"
    assert solution.iterations == expected["iterations"]
    np.testing.assert_allclose(solution.q, np.array(expected["q"]), rtol=0, atol=1e-12)
