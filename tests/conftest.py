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


#: A small scene of two curves (an open cubic and a filled closed polyline), frames 0..8.
TWO_CURVES = """\
inbetween: 1
canvas: {width: 64, height: 48, background: "#ffffff"}
timing: {frames: [0, 8]}
curves:
  arc:
    style: {stroke: "#222222", width: 2}
    keys:
      - {t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}
      - {t: 4, cvs: [[6, 38], [14, 6], [34, 12], [40, 38]]}
      - {t: 8, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}
  box:
    basis: polyline
    closed: true
    style: {stroke: none, fill: "#3366cc"}
    keys:
      - {t: 0, cvs: [[50, 5], [60, 5], [60, 15]]}
      - {t: 8, cvs: [[48, 5], [58, 5], [58, 15]]}
"""

#: One open cubic over frames 0..9: ten quick frames for the output-folder tests.
ONE_ARC = """\
inbetween: 1
canvas: {width: 64, height: 48, background: "#ffffff"}
timing: {frames: [0, 9]}
curves:
  arc:
    style: {stroke: "#222222", width: 2}
    keys:
      - {t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}
      - {t: 9, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}
"""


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
