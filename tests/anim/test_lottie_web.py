"""animation.json (``--format lottie``) played by the real lottie-web in headless Chromium.

Frames 0-6 of ``samples/mickey.yaml`` are rendered with ``--format lottie,png``; a page in
``tmp_path`` holds the vendored lottie-web player (``tests/anim/vendor/lottie.min.js``, see
the README there) and our animation JSON inline, so nothing is fetched and it works from
``file://``. The player must load it with no console error, report our frame count and
frame rate, and ``goToAndStop(k, true)`` must show frame k: one layer per curve, each
with its stroke (and fill) path, and a picture that matches our PNG of frame k.
Skips, saying why, only where /usr/bin/chromium or /usr/bin/chromedriver is missing
(the ``browser`` fixture of ``tests/anim/test_html.py``).
"""

from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.anim.html import json_for_html
from inbetween_cli.anim.lottie import channel
from tests.anim.test_html import ROOT, browser, errors  # noqa: F401  (browser: a fixture)

VENDOR = Path(__file__).resolve().parent / "vendor"
FRAMES = 7  # frames 0-6
W, H = 640, 480

PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>lottie-web</title>
<style>html, body {{ margin: 0; background: #808080; }}
#stage {{ width: {w}px; height: {h}px; }}</style>
<script>{player}</script>
</head><body><div id="stage"></div>
<script type="application/json" id="animation">{data}</script>
<script>
window.loaded = false;
window.failed = null;
var anim = lottie.loadAnimation({{
  container: document.getElementById("stage"),
  renderer: "svg",
  loop: false,
  autoplay: false,
  animationData: JSON.parse(document.getElementById("animation").textContent)
}});
anim.addEventListener("DOMLoaded", function () {{ window.loaded = true; }});
anim.addEventListener("data_failed", function () {{ window.failed = "data_failed"; }});
anim.addEventListener("error", function (e) {{ window.failed = String(e && e.nativeError); }});
</script></body></html>
"""


def page_for(animation: Path, target: Path) -> Path:
    """``target``: a page playing ``animation`` with the vendored lottie-web, all inline."""
    player = (VENDOR / "lottie.min.js").read_text(encoding="utf-8")
    assert "</script" not in player.lower() and "<!--" not in player
    data = json_for_html(json.loads(animation.read_text(encoding="utf-8")))
    target.write_text(PAGE.format(w=W, h=H, player=player, data=data), encoding="utf-8")
    return target


@pytest.fixture(scope="module")
def mickey(tmp_path_factory):
    """Frames 0-6 of mickey.yaml: animation.json and the PNGs, and the page playing it."""
    base = tmp_path_factory.mktemp("mickey-lottie")
    done = subprocess.run(
        [sys.executable, "-m", "inbetween_cli", "render", "samples/mickey.yaml", "-o", str(base / "out")]
        + ["--frames", f"0:{FRAMES - 1}", "--format", "lottie,png", "-j", "1", "-q"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "INBETWEEN_NO_FSYNC": "1"},
    )
    assert done.returncode in (0, 1), done.stderr  # 1: mickey's head-area is violated
    page_for(base / "out" / "animation.json", base / "lottie.html")
    return base


@pytest.fixture
def player(browser, mickey):  # noqa: F811
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get((mickey / "lottie.html").as_uri())
    WebDriverWait(browser, 10).until(lambda d: d.execute_script("return window.loaded || !!window.failed"))
    assert browser.execute_script("return window.failed") is None
    return browser


def go(driver, k: int) -> None:
    driver.execute_script(f"anim.goToAndStop({k}, true)")


def shot(driver) -> np.ndarray:
    png = driver.find_element("id", "stage").screenshot_as_png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def ours(mickey: Path, k: int) -> np.ndarray:
    png = mickey / "out" / f"frame_{k:04d}.png"
    return np.asarray(Image.open(png).convert("RGB"), dtype=np.int16)


def layers(driver) -> list[dict]:
    """Each visible layer's name and its painted paths (``d``, fill, stroke) in the SVG."""
    return driver.execute_script(
        """
        return anim.renderer.elements.filter(function (e) { return e && !e.hidden; })
          .map(function (e) {
            var g = e.layerElement || e.baseElement;
            return {
              name: e.data.nm,
              type: e.data.ty,
              shown: g.style.display !== "none",
              paths: Array.prototype.map.call(g.querySelectorAll("path"), function (p) {
                return {d: p.getAttribute("d") || "", fill: p.getAttribute("fill"),
                        stroke: p.getAttribute("stroke")};
              })
            };
          });
        """
    )


def test_every_colour_channel_reads_back_exactly_floored_or_rounded():
    """lottie-web paints ``floor(c * 255)`` (in doubles, as here): every 0-255 survives."""
    for v in range(256):
        c = float(channel(v))
        assert 0 <= c <= 1 and math.floor(c * 255) == round(c * 255) == v, (v, c)


def test_loads_without_console_errors_and_reports_frames_and_rate(player, mickey):
    doc = json.loads((mickey / "out" / "animation.json").read_text())
    assert (doc["ip"], doc["op"], doc["fr"]) == (0, FRAMES, 24)
    assert errors(player) == []
    assert player.execute_script("return anim.totalFrames") == FRAMES
    assert player.execute_script("return anim.frameRate") == 24
    assert player.execute_script("return [anim.animationData.w, anim.animationData.h]") == [W, H]


@pytest.mark.parametrize("k", [0, 3, 6])
def test_go_to_and_stop_shows_frame_k_one_path_per_curve(player, k):
    go(player, k)
    assert player.execute_script("return anim.currentFrame") == k
    shown = {layer["name"]: layer for layer in layers(player)}
    assert set(shown) == {"head", "nose", "background"}
    assert all(layer["shown"] for layer in shown.values())
    # each curve is one path per paint (the fill below the stroke, as in SVG): the head
    # filled and stroked, the nose stroked only
    head = [(p["fill"], p["stroke"]) for p in shown["head"]["paths"]]
    nose = [(p["fill"], p["stroke"]) for p in shown["nose"]["paths"]]
    assert len(head) == 2 and len(nose) == 1, (head, nose)
    # the scene's colours exactly (#f4d3b0 and #222222): lottie-web floors c * 255
    assert head == [("rgb(244,211,176)", None), (None, "rgb(34,34,34)")]
    assert nose == [(None, "rgb(34,34,34)")]
    for name in ("head", "nose"):
        assert all(p["d"].strip().startswith("M") and " C" in p["d"] for p in shown[name]["paths"]), name
    assert shown["head"]["paths"][0]["d"].rstrip().endswith("z")  # closed, the nose open
    assert not shown["nose"]["paths"][0]["d"].rstrip().endswith("z")
    assert errors(player) == []


def test_frame_k_looks_like_our_png_of_frame_k(player, mickey):
    """Hold keys: the player shows exactly our drawing k, not its neighbour or a blend."""
    pictures = {}
    for k in (2, 3, 4):
        go(player, k)
        pictures[k] = shot(player)
        assert pictures[k].shape == ours(mickey, k).shape == (H, W, 3)
    diff = {(k, j): np.abs(pictures[k] - ours(mickey, j)).mean() for k in pictures for j in pictures}
    for k in pictures:
        # the two rasterisers differ only in anti-aliasing along the edges
        assert diff[k, k] < 2, diff
        assert all(diff[k, k] < diff[k, j] for j in pictures if j != k), diff
    assert errors(player) == []
