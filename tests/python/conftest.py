"""Shared helpers of the Python tests: the command line of the same build (TORQ_CLI), the
source tree (TORQ_SOURCE_DIR) and coarse copies of the reference tasks. ctest sets both
variables and PYTHONPATH (python/CMakeLists.txt)."""
import json
import os
import pathlib
import re
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TORQ_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
TORQ_CLI = os.environ.get("TORQ_CLI", str(SOURCE_DIR / "build" / "bin" / "torq"))


def run_cli(*arguments, check=True):
    """Runs the torq command; returns the completed process."""
    process = subprocess.run([TORQ_CLI, *map(str, arguments)], capture_output=True, text=True)
    if check and process.returncode != 0:
        raise AssertionError(f"torq {' '.join(map(str, arguments))} failed "
                             f"({process.returncode}):\n{process.stdout}\n{process.stderr}")
    return process


def cli_json(*arguments, tmp_path):
    """The JSON the command writes with --output."""
    out = tmp_path / "out.json"
    run_cli(*arguments, "--output", out)
    return json.loads(out.read_text())


def coarse_task_file(name, rate, tmp_path):
    """tasks/NAME.yaml at another rate (knots per second), written to tmp_path."""
    text = (SOURCE_DIR / "tasks" / f"{name}.yaml").read_text()
    coarse, count = re.subn(r"(?m)^rate: .*$", f"rate: {rate}", text)
    assert count == 1, f"tasks/{name}.yaml has no single top-level rate"
    path = tmp_path / f"{name}_{rate}hz.yaml"
    path.write_text(coarse)
    return path


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def anymal_solution(tmp_path_factory):
    """A coarse ANYmal jump (10 Hz: contacts, stances, targets) solved by the command line:
    its solution.json."""
    directory = tmp_path_factory.mktemp("anymal_solution")
    task = coarse_task_file("anymal_jump", 10, directory)
    run_cli("solve", task, "--quiet", "--out", directory / "out")
    return directory / "out" / "solution.json"
