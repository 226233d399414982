"""What the Python module's tests share: the pmjtrace binary they check the module against
(PMJTRACE_BINARY, set by CTest), the repository, and the module itself, imported from the
build's package folder (PYTHONPATH, set by CTest)."""

import os
import subprocess
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
SCENE = REPOSITORY / "scenes" / "cornell-box.gltf"


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("PMJTRACE_BINARY", str(REPOSITORY / "build" / "pmjtrace"))
    assert Path(path).exists(), f"no pmjtrace at {path}"
    return path


@pytest.fixture(scope="session")
def cli(binary):
    """Runs the pmjtrace binary; returns its stdout (failing the test on an error)."""
    def run(*args):
        result = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        return result.stdout
    return run


def identical_exr(a, b):
    """Every channel of two EXRs, the exact state included, agrees bit for bit."""
    return subprocess.run(["idiff", "-a", "-fail", "0", "-failpercent", "0", "-warn", "0", str(a), str(b)],
                          capture_output=True).returncode == 0
