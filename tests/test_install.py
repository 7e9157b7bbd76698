"""A real (non-editable) ``pip install .`` ships the hyperparameter files and the Zoo finds them.

In the source tree ``sb3_bnaf/hyperparams`` is a link to the top-level ``hyperparams/``; this
checks that setuptools copies the files themselves into the built package. The install goes
into a folder (``pip install --target``, no dependencies: the test venv has them) from a copy
of the source tree, so the working tree is not touched; the installed copy is then imported
from another directory, ahead of the editable install.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
ALGOS = ("naf", "bnaf", "rb_bnaf", "gb_bnaf", "ddpg")
_SKIP = shutil.ignore_patterns(".git", ".venv", "build", "dist", "logs", "*.egg-info", "__pycache__", ".*_cache", "benchmarks")


@pytest.mark.slow
def test_non_editable_install_finds_the_hyperparameter_files(tmp_path: Path) -> None:
    source, target, elsewhere = tmp_path / "src", tmp_path / "site", tmp_path / "cwd"
    shutil.copytree(REPO, source, symlinks=True, ignore=_SKIP)
    elsewhere.mkdir()
    # --no-build-isolation: build with the test venv's setuptools (no download of build requirements).
    install = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation", "--target", str(target)]
    result = subprocess.run([*install, str(source)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]

    installed = target / "sb3_bnaf" / "hyperparams"
    assert installed.is_dir() and not installed.is_symlink()
    for algo in ALGOS:
        assert not (installed / f"{algo}.yml").is_symlink()
        assert (installed / f"{algo}.yml").read_text() == (REPO / "hyperparams" / f"{algo}.yml").read_text()
    tuned_files = list((REPO / "hyperparams" / "tuned").glob("*.yml"))
    assert tuned_files
    for tuned in tuned_files:  # the Optuna-tuned files ship too (not the studies)
        assert (installed / "tuned" / tuned.name).read_text() == tuned.read_text()
    assert not (installed / "tuned" / "studies").exists()
    improved_files = list((REPO / "hyperparams" / "improved").glob("*.yml"))
    assert improved_files
    for improved in improved_files:  # the presets of issue #17 (make train reads them) ship too
        assert (installed / "improved" / improved.name).read_text() == improved.read_text()

    env = {**os.environ, "PYTHONPATH": str(target)}
    check = (
        "import sb3_bnaf, sb3_bnaf.zoo as zoo; "
        "print(sb3_bnaf.__file__); print(zoo.hyperparams_file('gb_bnaf')); print(zoo.default_config('ddpg', 'Pendulum-v1'))"
    )
    result = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, cwd=elsewhere, env=env, timeout=120)
    assert result.returncode == 0, result.stderr[-3000:]
    module, gb_file, ddpg_file = result.stdout.split()
    assert Path(module).is_relative_to(target), "imported the working tree instead of the installed copy"
    assert Path(gb_file).is_file() and Path(gb_file).is_relative_to(target)
    assert Path(ddpg_file).is_relative_to(target)

    # The Zoo's train reads the installed file (no --conf-file), end to end.
    train = [sys.executable, "-m", "sb3_bnaf.train", "--algo", "naf", "--env", "sb3_bnaf/Pendulum-v0", "-n", "60"]
    train += ["-f", str(tmp_path / "logs"), "--num-threads", "1", "--eval-freq", "-1", "--verbose", "0"]
    result = subprocess.run(train, capture_output=True, text=True, cwd=elsewhere, env=env, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert f"Loading hyperparameters from: {target / 'sb3_bnaf' / 'hyperparams' / 'naf.yml'}" in result.stdout
