"""The player with ``--repair``: each repaired constraint's CV move per frame beside its residual.

The data (:func:`~inbetween_cli.anim.feed.repair_moves`, and what ``index.html`` carries),
then the page in the real headless Chromium of ``test_html`` (its ``browser`` fixture).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest

from inbetween_cli.anim.feed import AnimationFeed, repair_moves
from inbetween_cli.anim.html import HtmlPlayerWriter
from tests.anim.frames import frame
from tests.anim.test_html import ROOT, browser, errors, write_player  # noqa: F401  (browser: a fixture)


def part(frames, residual, moves=None, **kw):
    p = {
        "label": kw.pop("label", "p"),
        "unit": "px",
        "tolerance": 1.0,
        "verdict": kw.pop("verdict", "observed"),
    }
    p["series"] = {"frames": frames, "residual": residual}
    if moves is not None:
        p["repair"] = {"max_correction": max(m for m in moves if m is not None), "frame": 0, "moves": moves}
    return p | kw


def data_of(page: str) -> dict:
    (text,) = re.findall(r'<script type="application/json" id="ib-data">(.*?)</script>', page)
    return json.loads(text)


# ---- the data ------------------------------------------------------------------------------


def test_repair_moves_per_frame_the_largest_over_the_repaired_parts_none_where_not_measured():
    report = {
        "constraints": [
            {"name": "linear", "parts": [part([0, 1, 2, 3], [0.0] * 4)]},  # never repaired: left out
            {
                "name": "area",
                "parts": [
                    part([0, 1, 2, 3], [0.1] * 4, [0.0, 2.0, None, 1.0]),
                    part([1, 2, 3], [0.1] * 3, [5.0, float("nan"), 0.5]),
                    part([0, 1, 2, 3], [0.0] * 4),  # guaranteed beside them: no repair
                ],
            },
            {"name": "short", "parts": [part([0, 1, 2, 3], [0.1] * 4, [1.0, 2.0])]},  # moves cut short
            {"name": "no-series", "parts": [{"label": "q", "repair": {"moves": [1.0]}, "series": None}]},
        ]
    }
    moves = repair_moves(report, [0, 1, 2, 3, 4])
    assert list(moves) == ["area", "short"]
    assert moves["area"] == [0.0, 5.0, None, 1.0, None]  # frame 2: neither part measured; 4: outside
    assert moves["short"] == [1.0, 2.0, None, None, None]
    assert repair_moves({"constraints": []}, [0, 1]) == {}
    assert repair_moves(report, [3, 1]) == {"area": [1.0, 5.0], "short": [None, 2.0]}


def test_the_page_carries_the_moves_and_only_with_a_repair(tmp_path):
    frames = [frame(n) for n in range(4)]
    report = {"constraints": [{"name": "area", "verdict": "repaired", "parts": []}]}
    series = {"area": [0.0, 0.5, 0.2, 0.1]}
    page = write_player(tmp_path / "a.html", frames, report, series).decode()
    assert "moves" not in data_of(page)  # a render without --repair: the page as before

    w = HtmlPlayerWriter(str(tmp_path / "b.html"), width=64, height=48, fps=24)
    for f in frames:
        w.add_frame(f)
    w.close(report, series, {"area": [0.0, 1.5, None, float("inf")]})
    assert data_of((tmp_path / "b.html").read_text())["moves"] == [["area", [0.0, 1.5, None, None]]]

    w = HtmlPlayerWriter(str(tmp_path / "c.html"), width=64, height=48, fps=24)
    w.add_frame(frames[0])
    with pytest.raises(ValueError, match="moves 'area' has 2 values for 1 frames"):
        w.close(report, {"area": [0.0]}, {"area": [0.0, 1.0]})
    assert not (tmp_path / "c.html").exists()


def test_the_feed_gives_the_player_the_reports_moves_at_its_frames(tmp_path):
    report = {
        "constraints": [
            {"name": "area", "verdict": "repaired", "parts": [part([2, 3, 4], [0.1] * 3, [1.0, 2.0, 3.0])]}
        ]
    }
    feed = AnimationFeed(["html"], str(tmp_path), width=64, height=48, fps=24)
    for i, n in enumerate(range(3, 6)):
        feed.add(frame(n), i, float(n))
    feed.close(report, {"area": [0.1, 0.1, None]})
    data = data_of((tmp_path / "index.html").read_text())
    assert data["moves"] == [["area", [2.0, 3.0, None]]]  # frames 3, 4, 5 of the report's 2, 3, 4
    assert data["report"] == report


# ---- the page in Chromium ------------------------------------------------------------------


@pytest.fixture(scope="module")
def repaired(tmp_path_factory):
    """Frames 0-5 of mickey.yaml rendered with --format html --repair: head-area is repaired."""
    out = tmp_path_factory.mktemp("repaired")
    done = subprocess.run(
        [sys.executable, "-m", "inbetween_cli", "render", "samples/mickey.yaml", "-o", str(out)]
        + ["--frames", "0:5", "-j", "1", "-q", "--format", "html", "--repair"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "INBETWEEN_NO_FSYNC": "1"},
    )
    assert done.returncode == 0, done.stderr
    return out


def test_repair_render_gives_the_same_bytes_twice(repaired, tmp_path):
    subprocess.run(
        [sys.executable, "-m", "inbetween_cli", "render", "samples/mickey.yaml", "-o", str(tmp_path)]
        + ["--frames", "0:5", "-j", "1", "-q", "--format", "html", "--repair"],
        cwd=ROOT,
        check=True,
        env={**os.environ, "INBETWEEN_NO_FSYNC": "1"},
    )
    assert (tmp_path / "index.html").read_bytes() == (repaired / "index.html").read_bytes()


def test_the_repaired_constraint_charts_its_cv_moves_and_says_repaired(browser, repaired):  # noqa: F811
    report = json.loads((repaired / "report.json").read_text())
    (head,) = [c for c in report["constraints"] if c["verdict"] == "repaired"]
    moves = head["parts"][0]["repair"]["moves"]
    assert len(moves) == 6 and all(m is not None for m in moves)

    browser.get((repaired / "index.html").as_uri())
    assert errors(browser) == []
    panels = browser.find_elements("css selector", "#constraints .constraint")
    classes = [p.get_attribute("class") for p in panels]
    assert classes == ["constraint guaranteed", "constraint repaired"]
    fixed = panels[1]
    assert fixed.find_element("css selector", ".badge").text == "\u2713 repaired"
    assert "1 repaired" in browser.find_element("id", "summary").text
    # the move line: one point per frame, a path through all six, its own axis label
    line = fixed.find_element("css selector", "svg.chart path.moves").get_attribute("d")
    assert len(re.findall(r"[ML]", line)) == 6 and line.count("M") == 1
    assert len(fixed.find_elements("css selector", "svg.chart circle.mv")) == 6
    assert len(fixed.find_elements("css selector", "svg.chart circle.pt")) == 6  # the residual's
    labels = [t.get_property("textContent") for t in fixed.find_elements("css selector", "svg.chart text")]
    assert "CV move (px)" in labels
    assert not panels[0].find_elements("css selector", "path.moves, circle.mv, .move-title")
    fixed.find_element("css selector", "details summary").click()
    row = fixed.find_element("css selector", "details tr.repair").text
    fix = head["parts"][0]["repair"]
    assert row.split()[:7] == ["repair", "moved", "CVs", "by", "up", "to", f"{fix['max_correction']:.3g}"]
    assert f"px (frame {fix['frame']}), residual after" in row
    # the frame readout gives the move, and the move points are ordered like the frames
    browser.execute_script("inbetweenPlayer.show(3)")
    assert f"CV move {float(f'{moves[3]:.3g}'):g} px" in fixed.find_element("css selector", ".now").text
    ys = [float(c.get_attribute("cy")) for c in fixed.find_elements("css selector", "circle.mv")]
    assert ys[0] == max(ys) and ys == sorted(ys, reverse=True)  # 0 px at the key, then growing
    fixed.find_elements("css selector", "circle.mv")[4].click()
    assert browser.find_element("id", "frame-number").text == "4"


def test_an_unmeasured_frame_breaks_the_move_line(browser, tmp_path):  # noqa: F811
    report = {
        "constraints": [{"name": "area", "verdict": "repaired", "unit": "px", "tolerance": 1.0, "parts": []}]
    }
    w = HtmlPlayerWriter(str(tmp_path / "index.html"), width=64, height=48, fps=24)
    for n in range(5):
        w.add_frame(frame(n))
    w.close(report, {"area": [0.5] * 5}, {"area": [0.0, 1.0, None, 3.0, 2.0]})
    browser.get((tmp_path / "index.html").as_uri())
    assert errors(browser) == []
    d = browser.find_element("css selector", "svg.chart path.moves").get_attribute("d")
    assert re.findall(r"[ML]", d) == ["M", "L", "M", "L"]
    assert [c.get_attribute("data-index") for c in browser.find_elements("css selector", "circle.mv")] == [
        "0",
        "1",
        "3",
        "4",
    ]
