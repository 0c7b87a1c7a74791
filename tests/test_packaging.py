"""What pyproject.toml, the Makefile and .ci/run promise, read without installing anything."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_license_is_an_spdx_string() -> None:
    """A table is deprecated by setuptools >= 77, which printed the warning on every install."""
    assert PROJECT["project"]["license"] == "MIT"
    (setuptools,) = [r for r in PROJECT["build-system"]["requires"] if r.startswith("setuptools")]
    assert setuptools == "setuptools>=77"


def test_python_floor_is_the_tested_one() -> None:
    """aggdraw 1.4.1 needs 3.11: the floor says so, and the suite runs on a version it allows."""
    assert PROJECT["project"]["requires-python"] == ">=3.11"
    assert sys.version_info >= (3, 11)
    assert PROJECT["tool"]["ruff"]["target-version"] == "py311"
    assert PROJECT["tool"]["mypy"]["python_version"] == "3.11"


def test_test_tools_are_dev_dependencies_only() -> None:
    names = {re.split(r"[<>=\[ ]", r)[0].lower() for r in PROJECT["project"]["optional-dependencies"]["dev"]}
    assert {"pytest", "hypothesis", "ruff", "mypy", "jsonschema"} <= names
    runtime = {re.split(r"[<>=\[ ]", r)[0].lower() for r in PROJECT["project"]["dependencies"]}
    assert not runtime & names


def dry_run(*args: str) -> list[str]:
    """The commands ``make -n -B ARGS`` would run (every target as if out of date).

    Not the calling make's flags or variables: ``make test ARGS=x`` passes them on.
    """
    if shutil.which("make") is None:
        pytest.skip("no make on this machine")
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    done = subprocess.run(
        ["make", "--no-print-directory", "-n", "-B", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return [line.rstrip() for line in done.stdout.splitlines()]


def test_demo_installs_what_rendering_needs_and_test_adds_the_tools() -> None:
    demo = dry_run("demo")
    assert any(line.endswith("pip install --quiet -e .") for line in demo)
    assert not [line for line in demo if "[dev]" in line or "pytest" in line]
    test = dry_run("test")
    (extras,) = [line.split("'.[")[1].rstrip("]'") for line in test if "pip install --quiet -e '.[" in line]
    assert {"dev", "video", "mesh", "fast"} <= set(
        extras.split(",")
    )  # the tests of every optional format run
    assert test[-1] == SUITE


#: The suite as `make test` runs it: two processes (pytest-xdist, in the dev extra), a file each.
SUITE = ".venv/bin/python -m pytest -n 2 --dist loadfile"


def test_bench_takes_its_options_through_make() -> None:
    assert dry_run("bench", "ARGS=--quick")[-1] == ".venv/bin/python -m bench --quick"
    assert dry_run("bench-quick")[-1] == ".venv/bin/python -m bench --quick"
    assert dry_run("bench")[-1] == ".venv/bin/python -m bench"


def test_ci_runs_check_and_test_and_the_suite_once() -> None:
    script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    (make,) = [line for line in script.splitlines() if line.startswith("make ")]
    goals = make.split()[1:]
    assert set(goals) == {"check", "test"}
    commands = dry_run(*goals)
    assert commands.count(SUITE) == 1
    for step in ("ruff check .", "ruff format --check .", "inbetween schema", "tools.samples --check"):
        assert any(step in line for line in commands), step
