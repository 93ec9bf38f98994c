"""The dynamics functions from Python give what `torq model eval` gives for the same state,
keep their model alive and allocate no growing memory."""
import gc
import json
import os
import tracemalloc

import numpy as np
import pytest

import torq
from conftest import cli_json, run_cli


def assert_same(python_value, cli_value, what):
    np.testing.assert_allclose(np.asarray(python_value), np.asarray(cli_value, dtype=float),
                               rtol=1e-13, atol=1e-13, err_msg=what)


def contacts_of(state):
    contacts = [(c["frame"], c["type"]) for c in state["contacts"]]
    forces = np.concatenate([c["force"] for c in state["contacts"]]) if contacts else np.zeros(0)
    return contacts, forces


def check_against_cli(robot_name, state_arguments, tmp_path, frames):
    frame_arguments = [argument for frame in frames for argument in ("--frame", frame)]
    expected = cli_json("model", "eval", robot_name, *state_arguments, *frame_arguments,
                        "--derivatives", tmp_path=tmp_path)
    state = expected["state"]
    model = torq.load_robot(robot_name).model
    data = torq.Data(model)
    q, v, a, tau = (np.array(state[key], dtype=float) for key in ("q", "v", "a", "tau"))
    contacts, forces = contacts_of(state)

    assert_same(torq.inverse_dynamics(model, data, q, v, a, contacts, forces),
                expected["inverse_dynamics"], "inverse_dynamics")
    assert_same(torq.forward_dynamics(model, data, q, v, tau, contacts, forces),
                expected["forward_dynamics"], "forward_dynamics")
    assert_same(torq.mass_matrix(model, data, q), expected["mass_matrix"], "mass_matrix")
    assert_same(torq.nonlinear_effects(model, data, q, v), expected["nonlinear_effects"],
                "nonlinear_effects")
    assert_same(torq.gravity(model, data, q), expected["gravity"], "gravity")
    assert_same(torq.center_of_mass(model, data, q), expected["center_of_mass"],
                "center_of_mass")
    if contacts:
        assert_same(torq.contact_jacobian(model, data, q, contacts),
                    expected["contact_jacobian"], "contact_jacobian")
    for frame in frames:
        position, rotation = torq.frame_placement(model, data, q, frame)
        assert_same(position, expected["frames"][frame]["position"], frame + " position")
        assert_same(rotation, expected["frames"][frame]["rotation"], frame + " rotation")

    dq, dv, da = torq.inverse_dynamics_derivatives(model, data, q, v, a, contacts, forces)
    for name, value in (("dq", dq), ("dv", dv), ("da", da)):
        assert_same(value, expected["d_inverse_dynamics"][name], "d_inverse_dynamics " + name)
    generalized = np.concatenate([np.zeros(model.nv - model.num_actuated), tau])
    dq, dv, dtau = torq.forward_dynamics_derivatives(model, data, q, v, generalized, contacts,
                                                     forces)
    for name, value in (("dq", dq), ("dv", dv), ("dtau", dtau)):
        assert_same(value, expected["d_forward_dynamics"][name], "d_forward_dynamics " + name)


@pytest.mark.parametrize("robot_name,frames", [("iiwa14", ["iiwa_link_ee"]),
                                               ("anymal_b", ["LF_FOOT", "base"]),
                                               ("talos", ["leg_left_6_link"])])
def test_random_states_equal_the_command_line(robot_name, frames, tmp_path):
    for seed in (1, 7):
        check_against_cli(robot_name, ["--random", seed], tmp_path, frames)


def test_states_with_contacts_equal_the_command_line(tmp_path):
    anymal = torq.load_robot("anymal_b")
    state = {"q": anymal.reference_configurations["standing"].tolist(),
             "v": np.linspace(-0.5, 0.5, 18).tolist(), "a": np.linspace(1, -1, 18).tolist(),
             "tau": np.linspace(-3, 3, 12).tolist(),
             "contacts": [{"frame": "LF_FOOT", "type": "point", "force": [1, 2, 70]},
                          {"frame": "RH_FOOT", "type": "point", "force": [-3, 0, 65]}]}
    (tmp_path / "anymal.json").write_text(json.dumps(state))
    check_against_cli("anymal_b", ["--input", tmp_path / "anymal.json"], tmp_path, ["LF_FOOT"])

    talos = torq.load_robot("talos")
    state = {"q": talos.reference_configurations["half_sitting"].tolist(),
             "contacts": [{"frame": "leg_left_6_link", "type": "surface",
                           "force": [5, -2, 400, 1, -3, 0.5]},
                          {"frame": "leg_right_6_link", "type": "surface",
                           "force": [-5, 2, 420, -1, 2, 0]}]}
    (tmp_path / "talos.json").write_text(json.dumps(state))
    check_against_cli("talos", ["--input", tmp_path / "talos.json"], tmp_path,
                      ["leg_left_6_link"])


def test_model_matches_model_info(tmp_path):
    for name in torq.builtin_robot_names():
        info = json.loads(run_cli("model", "info", name, "--json").stdout)
        robot = torq.load_robot(name)
        model = robot.model
        assert robot.builtin and robot.source == name
        assert (model.nq, model.nv, model.floating_base) == (info["nq"], info["nv"],
                                                             info["floating_base"])
        assert model.actuated_joint_names == info["joint_names"]
        assert model.frame_names == info["frames"]
        assert model.locked_joints == pytest.approx(info["locked_joints"])
        assert model.total_mass == pytest.approx(info["mass"], rel=1e-12)
        assert sorted(robot.reference_configurations) == sorted(info["reference_poses"])
        for pose, q in info["reference_poses"].items():
            np.testing.assert_allclose(robot.reference_configurations[pose], q, atol=1e-14)
        assert model.lower_position_limit.shape == (model.nq,)
        assert not model.lower_position_limit.flags.writeable  # a view into the model


def test_objects_keep_their_model_alive():
    data = torq.Data(torq.load_robot("iiwa14").model)  # the robot is dropped here
    model = data.model
    gc.collect()
    q = np.full(model.nq, 0.3)
    assert torq.gravity(model, data, q).shape == (7,)
    task_model = torq.Task.from_dict({"robot": {"model": "iiwa14"}, "duration": 0.1,
                                      "rate": 10, "nominal": {"configuration": q}}).model
    gc.collect()
    assert task_model.nq == 7 and task_model.frame_index("iiwa_link_ee") >= 0


def test_frame_jacobian_moves_the_frame_as_finite_differences_say():
    model = torq.load_robot("iiwa14").model
    data = torq.Data(model)
    q = model.random_configuration(3)
    dq = 1e-7 * np.linspace(1, 2, model.nv)
    frame = "iiwa_link_ee"
    jacobian = torq.frame_jacobian(model, data, q, frame, "local_world_aligned")
    before, _ = torq.frame_placement(model, data, q, frame)
    after, _ = torq.frame_placement(model, data, q + dq, frame)
    np.testing.assert_allclose(after - before, jacobian[:3] @ dq, rtol=1e-5, atol=1e-12)


def test_thousand_calls_allocate_no_growing_memory():
    model = torq.load_robot("anymal_b").model
    data = torq.Data(model)
    q = model.random_configuration(5)
    v = np.linspace(-1, 1, model.nv)
    forces = np.array([0.0, 0.0, 70.0])

    def calls(count):
        for _ in range(count):
            torq.inverse_dynamics(model, data, q, v, v, ["LF_FOOT"], forces)
            torq.forward_dynamics(model, data, q, v, v)
            torq.mass_matrix(model, data, q)

    calls(100)  # warm-up: caches, free lists
    gc.collect()
    tracemalloc.start()
    first, _ = tracemalloc.get_traced_memory()
    calls(1000)
    gc.collect()
    after_thousand, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    # Each call returns a new array (an nv vector, an 18 x 18 matrix): 1000 of them kept would
    # be over 2.7 MB.
    assert after_thousand - first < 4096, after_thousand - first

    def resident_kib():
        with open("/proc/self/statm") as statm:
            return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024

    calls(1000)
    resident_before = resident_kib()
    calls(10000)
    # 10000 calls that each leaked even 64 bytes in C++ would add over 600 KiB.
    assert resident_kib() - resident_before < 256
