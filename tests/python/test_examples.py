"""The example scripts (examples/) run on coarse versions of the reference tasks: both
formulations solve, and the comparison is printed."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


@pytest.mark.parametrize("script,rate", [("iiwa_circle.py", 10), ("anymal_jump.py", 10),
                                         ("talos_jump.py", 10)])
def test_example_runs(script, rate, tmp_path):
    process = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "examples" / script), "--rate", str(rate), "--out",
         str(tmp_path), "--no-plot"], capture_output=True, text=True, env=dict(os.environ))
    assert process.returncode == 0, process.stdout + process.stderr
    assert "largest difference in q between the two" in process.stdout
    statuses = [line for line in process.stdout.splitlines() if line.startswith("status")]
    assert statuses and "solved" in statuses[0], process.stdout
    assert sorted(p.name for p in tmp_path.glob("*.json")) == sorted(
        f"{script[:-3]}-{dynamics}.json" for dynamics in ("forward", "inverse"))
