"""Bad input raises the documented exceptions with torq's messages, never a crash:
ValueError for bad values, fields and options, FileNotFoundError for missing files."""
import numpy as np
import pytest

import torq
from conftest import coarse_task_file


@pytest.fixture(scope="module")
def iiwa():
    model = torq.load_robot("iiwa14").model
    return model, torq.Data(model)


def test_wrong_sizes_name_the_argument(iiwa):
    model, data = iiwa
    q = np.zeros(7)
    with pytest.raises(ValueError, match=r"q: expected 7 entries, got 3"):
        torq.mass_matrix(model, data, np.zeros(3))
    with pytest.raises(ValueError, match=r"a: expected 7 entries, got 8"):
        torq.inverse_dynamics(model, data, q, q, np.zeros(8))
    with pytest.raises(ValueError, match=r"v: expected 7"):
        torq.nonlinear_effects(model, data, q, np.zeros(2))
    with pytest.raises(ValueError, match=r"tau: expected 7 generalized forces"):
        torq.forward_dynamics(model, data, q, q, np.zeros(4))
    with pytest.raises(ValueError, match=r"lambda \(contact forces\): expected 3 entries, got 0"):
        torq.inverse_dynamics(model, data, q, q, q, ["iiwa_link_ee"])


def test_frames_and_contacts_are_checked(iiwa):
    model, data = iiwa
    q = np.zeros(7)
    with pytest.raises(ValueError, match="unknown frame 'nowhere'"):
        torq.frame_placement(model, data, q, "nowhere")
    with pytest.raises(ValueError, match="index 999 out of range"):
        torq.frame_jacobian(model, data, q, 999)
    with pytest.raises(ValueError, match="reference: expected"):
        torq.frame_jacobian(model, data, q, "iiwa_link_ee", "global")
    with pytest.raises(ValueError, match="expected the type \"point\" or \"surface\""):
        torq.contact_jacobian(model, data, q, [("iiwa_link_ee", "line")])
    with pytest.raises(ValueError, match="unknown frame"):
        model.frame_index("nowhere")


def test_data_of_another_model_is_refused(iiwa):
    model, _ = iiwa
    other = torq.Data(torq.load_robot("anymal_b").model)
    with pytest.raises(ValueError, match="made for model 'anymal'"):
        torq.gravity(model, other, np.zeros(7))


def test_arrays_of_another_kind_are_type_errors(iiwa):
    model, data = iiwa
    with pytest.raises(TypeError):
        torq.gravity(model, data, "not an array")


def test_missing_files_are_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such URDF file"):
        torq.load_robot(str(tmp_path / "missing.urdf"))
    with pytest.raises(FileNotFoundError, match="cannot read the task file"):
        torq.Task.from_file(str(tmp_path / "missing.yaml"))
    with pytest.raises(FileNotFoundError, match="missing.json"):
        torq.Solution.load(str(tmp_path / "missing.json"))
    with pytest.raises(FileNotFoundError, match="SRDF"):
        torq.load_robot("iiwa14", srdf=str(tmp_path / "missing.srdf"))


def test_bad_robots_tasks_and_files_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="not a bundled robot"):
        torq.load_robot("no_such_robot")
    with pytest.raises(ValueError, match="no_such_joint"):
        torq.load_robot("iiwa14", locked_joints={"no_such_joint": 0.0})
    (tmp_path / "broken.urdf").write_text("<robot name='x'><link name='a'>")
    with pytest.raises(ValueError, match="broken.urdf"):
        torq.load_robot(str(tmp_path / "broken.urdf"))
    with pytest.raises(ValueError, match="duration"):
        torq.Task.from_dict({"robot": {"model": "iiwa14"}, "duration": -1, "rate": 10})
    with pytest.raises(ValueError, match="bogus"):
        torq.Task.from_dict({"robot": {"model": "iiwa14"}, "duration": 1, "rate": 10,
                             "bogus": 1})
    with pytest.raises(TypeError, match="is not a number"):
        torq.Task.from_dict({"robot": {"model": "iiwa14"}, "duration": object()})
    (tmp_path / "solution.json").write_text("{\"q\": [")
    with pytest.raises(ValueError, match="malformed JSON"):
        torq.Solution.load(str(tmp_path / "solution.json"))


def test_bad_solve_options_are_value_errors(tmp_path):
    task = torq.Task.from_file(str(coarse_task_file("iiwa_circle", 10, tmp_path)))
    with pytest.raises(ValueError, match=r"dynamics: expected \"forward\" or \"inverse\""):
        torq.solve(task, dynamics="sideways")
    with pytest.raises(ValueError, match=r"solver: expected \"ipopt\""):
        torq.solve(task, solver="snopt")
    with pytest.raises(ValueError, match="tolerance"):
        torq.solve(task, tolerance=-1.0)
    with pytest.raises(ValueError, match="no_such_option"):
        torq.solve(task, ipopt_options={"no_such_option": 3})
    with pytest.raises(ValueError, match="linear_solver"):
        torq.solve(task, linear_solver="ma99")
    with pytest.raises(TypeError):
        torq.solve(task, unknown_keyword=1)
