"""The scripts of examples/python run to completion (a user starts from them)."""

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO

SCRIPTS = sorted((REPO / "examples" / "python").glob("*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_example_runs(script, tmp_path):
    p = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.strip()


def test_there_are_the_four_examples_the_docs_name():
    names = {s.name for s in SCRIPTS}
    assert {"geometry_to_modes.py", "simulate_to_pandas.py", "fit_sample_record.py", "state_space_step.py"} <= names
