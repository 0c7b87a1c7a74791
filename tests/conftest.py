"""Helpers shared by the test files that run the command line in-process.

Import them as ``from tests.conftest import invoke``: ``tests/scene/conftest.py`` is also a
top-level ``conftest`` module to pytest, so ``from conftest import ...`` would find
whichever of the two was loaded last.
"""

from __future__ import annotations

import os
from pathlib import Path

from click.testing import CliRunner, Result

from inbetween_cli.cli import main

# Renders in tests write scratch folders: skip the fsync of every file (about 7 ms each on
# ext4), here and in the subprocesses the tests start. tests/output/test_atomic.py clears
# it to test the flushes themselves.
os.environ.setdefault("INBETWEEN_NO_FSYNC", "1")


def invoke(*args: str | Path) -> Result:
    """Run ``inbetween ARGS...`` in-process with click's CliRunner (stdout and stderr apart).

    An exception other than the exit is raised again, so a crash fails the test with its
    own traceback; and no traceback may reach the user's terminal.
    """
    result = CliRunner().invoke(main, [str(a) for a in args], prog_name="inbetween")
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    assert "Traceback" not in result.stderr and "Traceback" not in result.stdout, result.stderr
    return result
