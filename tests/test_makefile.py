"""The Makefile's oldest-torch job refuses a disk too small for its venv, saying so, without failing.

The job installs a CUDA build of the oldest supported torch (6.6 GB installed); on a full disk pip
used to fail half-way with "No space left on device" and fail CI. Here the required space is set
above what the disk has, so the check must skip both the install and the tests.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_oldest_torch_job_skips_with_the_figures_when_the_disk_is_too_small(tmp_path: Path) -> None:
    free_mb = shutil.disk_usage(REPO).free // 2**20
    need_mb = free_mb + 10**6
    venv = tmp_path / "oldest"
    result = subprocess.run(
        ["make", "-s", "test-oldest-torch", f"OLDEST_VENV={venv}", f"OLDEST_TORCH_NEED_MB={need_mb}"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert any(line.startswith("SKIPPED: the torch==") and f"needs {need_mb} MB free" in line for line in lines), lines
    assert any(line.startswith("SKIPPED: tests on torch==") for line in lines), lines
    # Nothing was installed: no interpreter, no completed-install marker.
    assert not (venv / "bin").exists() and not (venv / ".installed").exists()
    assert (venv / ".skipped").exists()
