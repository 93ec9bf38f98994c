"""`pip install --no-build-isolation .` (pyproject.toml, python/torq_build_backend.py) into a
virtual environment of the build's Python: the installed module imports from outside the
source tree and solves a task as the built one does. Nothing touches the system's Python,
and nothing is asked of a package index (--no-index)."""
import json
import os
import pathlib
import subprocess
import sys
import sysconfig

import numpy as np
import pytest

from conftest import SOURCE_DIR

EXT_SUFFIX = sysconfig.get_config_var("EXT_SUFFIX")  # the venv's Python is this one
BUILD_DIR = pathlib.Path(os.environ.get("TORQ_BUILD_DIR", SOURCE_DIR / "build"))

# A task of the bundled arm (no file of the source tree), 11 knots.
SOLVE_SCRIPT = """
import json, sys
import torq
task = torq.Task.from_dict({"name": "installed", "robot": {"model": "iiwa14"},
    "duration": 1.0, "rate": 10,
    "nominal": {"configuration": [0.0, 0.0, 0.0, -1.34, 0.0, 0.8, 0.0]},
    "targets": [{"frame": "iiwa_link_ee", "at": "end", "position": [0.5, 0.2, 0.6]}]})
solution = torq.solve(task)
print(json.dumps({"file": torq.__file__, "status": solution.status,
                  "iterations": solution.iterations, "q": solution.q.tolist()}))
"""


def outside_environment():
    """The environment without this build's module on the path (ctest sets PYTHONPATH)."""
    environment = dict(os.environ)
    environment.pop("PYTHONPATH", None)
    return environment


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    """A virtual environment of the build's own interpreter (ctest runs pytest with it): the
    module is built for it, and Debian's NumPy is among its system site packages."""
    path = tmp_path_factory.mktemp("install") / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(path)],
                   check=True)
    return path


def pip_install(python, build_dir, cwd):
    return subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation",
                           "--no-index", "--no-cache-dir", "--disable-pip-version-check",
                           "--config-settings", f"build-dir={build_dir}", str(SOURCE_DIR)],
                          capture_output=True, text=True, cwd=cwd, env=outside_environment())


def test_a_build_dir_of_another_tree_is_refused(venv, tmp_path):
    other = tmp_path / "other-build"
    other.mkdir()
    (other / "CMakeCache.txt").write_text("CMAKE_HOME_DIRECTORY:INTERNAL=/somewhere/else\n")
    installed = pip_install(venv / "bin" / "python", other, tmp_path)
    assert installed.returncode != 0
    assert "is the build of /somewhere/else" in installed.stdout + installed.stderr
    assert not list(venv.rglob("torq*.so"))


def test_a_build_dir_for_another_python_is_refused_before_building(venv, tmp_path):
    # A build of this tree whose Python makes modules of another ABI (a stand-in interpreter
    # that answers as no real CPython does).
    other_python = tmp_path / "python3.0"
    other_python.write_text("#!/bin/sh\necho .cpython-30-elsewhere.so\n")
    other_python.chmod(0o755)
    other = tmp_path / "other-build"
    other.mkdir()
    (other / "CMakeCache.txt").write_text(f"CMAKE_HOME_DIRECTORY:INTERNAL={SOURCE_DIR}\n"
                                          f"Python_EXECUTABLE:FILEPATH={other_python}\n")
    installed = pip_install(venv / "bin" / "python", other, tmp_path)
    output = installed.stdout + installed.stderr
    assert installed.returncode != 0
    assert f"builds the module for {other_python} (torq.cpython-30-elsewhere.so)" in output
    assert f"not for this Python ({venv / 'bin' / 'python'}, torq{EXT_SUFFIX})" in output
    assert "cmake --build" not in output  # nothing was built
    assert not list(venv.rglob("torq*.so"))


def test_pip_install_into_a_venv_imports_and_solves_outside_the_tree(venv, tmp_path):
    python = venv / "bin" / "python"
    installed = pip_install(python, BUILD_DIR, tmp_path)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    run = subprocess.run([str(python), "-c", SOLVE_SCRIPT], capture_output=True, text=True,
                         cwd=tmp_path, env=outside_environment())
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout.splitlines()[-1])
    module = pathlib.Path(result["file"])
    assert module.is_relative_to(venv), module
    assert module.with_name("torq.pyi").exists()

    # The same task solved by this build's module: the same solve.
    namespace = {}
    exec(SOLVE_SCRIPT.replace("print(", "answer = ("), namespace)
    expected = namespace["solution"]
    assert result["status"] == expected.status == "solved"
    assert result["iterations"] == expected.iterations
    np.testing.assert_array_equal(np.array(result["q"]), expected.q)

