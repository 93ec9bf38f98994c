"""torq.view writes the page `torq view` writes: byte for byte for the same solution file,
and for a solve's result the same data but the name it shows."""
import json
import re

import pytest

import torq
from conftest import coarse_task_file, run_cli


def page_data(path):
    """The JSON the page embeds (viewer/page.html's torq-data element), unescaped."""
    text = path.read_text()
    match = re.search(r'<script type="application/json" id="torq-data">(.*?)</script>', text,
                      re.S)
    assert match, path
    return json.loads(match.group(1))


def test_the_page_of_a_file_equals_torq_view(anymal_solution, tmp_path):
    run_cli("view", anymal_solution, "--out", tmp_path / "cli.html")
    torq.view(str(anymal_solution), tmp_path / "from_path.html")  # a str or a PathLike
    torq.view(torq.Solution.load(str(anymal_solution)), str(tmp_path / "from_loaded.html"))
    expected = (tmp_path / "cli.html").read_bytes()
    assert (tmp_path / "from_path.html").read_bytes() == expected
    assert (tmp_path / "from_loaded.html").read_bytes() == expected


def test_ghosts_in_the_order_given(anymal_solution, tmp_path):
    iiwa = coarse_task_file("iiwa_circle", 10, tmp_path)
    run_cli("solve", iiwa, "--quiet", "--out", tmp_path / "iiwa")
    iiwa_solution = tmp_path / "iiwa" / "solution.json"
    run_cli("view", anymal_solution, iiwa_solution, "--out", tmp_path / "cli.html")
    torq.view([anymal_solution, torq.Solution.load(str(iiwa_solution))], tmp_path / "py.html")
    assert (tmp_path / "py.html").read_bytes() == (tmp_path / "cli.html").read_bytes()


def test_a_solve_result_shows_as_its_saved_file_would(tmp_path):
    task = torq.Task.from_file(str(coarse_task_file("iiwa_circle", 10, tmp_path)))
    solution = torq.solve(task)
    solution.save(str(tmp_path / "solution.json"))
    run_cli("view", tmp_path / "solution.json", "--out", tmp_path / "cli.html")
    torq.view(solution, tmp_path / "py.html")
    expected = page_data(tmp_path / "cli.html")
    actual = page_data(tmp_path / "py.html")
    assert actual["solutions"][0].pop("file") == "solution of task iiwa_circle"
    expected["solutions"][0].pop("file")
    assert actual == expected


def test_bad_arguments_raise_and_write_nothing(anymal_solution, tmp_path):
    page = tmp_path / "page.html"
    with pytest.raises(FileNotFoundError, match="missing.json"):
        torq.view([anymal_solution, tmp_path / "missing.json"], page)
    broken = tmp_path / "broken.json"
    broken.write_text(anymal_solution.read_text().replace('"times"', '"timez"'))
    with pytest.raises(ValueError, match="broken.json: times: missing"):
        torq.view(broken, page)
    with pytest.raises(TypeError, match="view: expected a torq.Solution or the path"):
        torq.view(42, page)
    with pytest.raises(ValueError, match="at least one solution"):
        torq.view([], page)
    with pytest.raises(TypeError, match="view: path: expected a str or os.PathLike, got int"):
        torq.view(anymal_solution, 3)
    assert not page.exists()
