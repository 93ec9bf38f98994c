"""torq.simulate plays a plan back as `torq simulate` does: the same simulation.json and
tracking.csv for the same solution and options, arrays that are simulation.json's rows, and
the documented exceptions for bad options."""
import json

import numpy as np
import pytest

import torq
from conftest import run_cli


def simulate_with_cli(solution, out, *options):
    process = run_cli("simulate", solution, "--out", out, *options, check=False)
    assert process.returncode in (0, 4), process.stderr  # followed or not: both are results
    return (json.loads((out / "simulation.json").read_text()),
            (out / "tracking.csv").read_text(), process.returncode)


@pytest.mark.parametrize("python_options, cli_options", [
    ({}, []),
    ({"controller": "pd", "control_rate": 200, "sim_rate": 2000, "gains": (80, 1.5),
      "duration": 0.8},
     ["--controller", "pd", "--control-rate", "200", "--sim-rate", "2000", "--gains", "80,1.5",
      "--duration", "0.8"]),
])
def test_equals_torq_simulate(anymal_solution, tmp_path, python_options, cli_options):
    expected, csv, exit_code = simulate_with_cli(anymal_solution, tmp_path / "cli", *cli_options)
    simulation = torq.simulate(str(anymal_solution), **python_options)
    assert json.loads(simulation.to_json()) == expected
    assert simulation.tracking_csv == csv
    assert simulation.followed == (exit_code == 0) == expected["summary"]["followed"]
    assert simulation.failures == expected["summary"]["failures"]
    assert simulation.summary == expected["summary"]
    assert simulation.settings == expected["simulation"]
    np.testing.assert_array_equal(simulation.times, expected["times"])
    for name, value in (("q", simulation.q), ("v", simulation.v), ("tau", simulation.tau),
                        ("lambda", simulation.lambda_)):
        np.testing.assert_array_equal(value, np.array(expected[name]), err_msg=name)
    # A Simulation is a Solution: saved, it is simulation.json; the viewer shows it.
    simulation.save(str(tmp_path / "saved.json"))
    assert json.loads((tmp_path / "saved.json").read_text()) == expected
    torq.view(simulation, tmp_path / "page.html")


def test_a_loaded_solution_and_per_joint_gains(anymal_solution, tmp_path):
    plan = torq.Solution.load(str(anymal_solution))
    kp = np.linspace(60, 120, plan.tau.shape[1])
    (tmp_path / "gains.json").write_text(json.dumps({"kp": kp.tolist(), "kd": 2}))
    expected, csv, _ = simulate_with_cli(anymal_solution, tmp_path / "cli", "--gains-file",
                                         tmp_path / "gains.json", "--duration", "0.6")
    simulation = torq.simulate(plan, gains=(kp, np.int64(2)), duration=0.6)
    assert json.loads(simulation.to_json()) == expected  # plan: the loaded file's path
    assert simulation.tracking_csv == csv


def test_bad_options_raise(anymal_solution, tmp_path):
    with pytest.raises(ValueError, match='controller: expected "feedforward", "pd"'):
        torq.simulate(anymal_solution, controller="open-loop")
    with pytest.raises(ValueError, match="control_rate: expected a positive number"):
        torq.simulate(anymal_solution, control_rate=0)
    with pytest.raises(ValueError, match="whole multiple of the control rate"):
        torq.simulate(anymal_solution, control_rate=400, sim_rate=1000)
    with pytest.raises(ValueError, match=r"gains: kd: expected a number or 12 \(one per"):
        torq.simulate(anymal_solution, gains=(100, [1.0, 2.0]))
    with pytest.raises(ValueError, match=r"gains: kp: expected gains >= 0 \(joint LF_HAA\)"):
        torq.simulate(anymal_solution, gains=(-1, 2))
    with pytest.raises(ValueError, match=r"gains: expected a pair \(kp, kd\)"):
        torq.simulate(anymal_solution, gains=(1, 2, 3))
    with pytest.raises(TypeError, match=r"gains: expected a pair \(kp, kd\), got int"):
        torq.simulate(anymal_solution, gains=100)
    with pytest.raises(TypeError, match=r"gains: kp: expected numbers, got \['a'\]"):
        torq.simulate(anymal_solution, gains=(["a"], 2))
    with pytest.raises(TypeError, match=r"gains: kd: expected a number or a list, got str"):
        torq.simulate(anymal_solution, gains=(1, "2"))
    with pytest.raises(FileNotFoundError, match="missing.json"):
        torq.simulate(tmp_path / "missing.json")
    with pytest.raises(TypeError, match="simulate: expected a torq.Solution"):
        torq.simulate({"q": []})
