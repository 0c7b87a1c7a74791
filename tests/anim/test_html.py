"""index.html, the flip-book player: the file itself, then the page in a real headless Chromium.

The browser tests drive Debian's ``chromium`` with ``chromium-driver`` through selenium
(one browser for the module, a scene of six frames); they skip, saying why, only where
/usr/bin/chromium or /usr/bin/chromedriver is missing (``.ci/run`` installs both).
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import tracemalloc
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.anim.html import HtmlPlayerWriter, json_for_html
from inbetween_cli.errors import RenderError
from inbetween_cli.render.svg import to_svg
from tests.anim.frames import frame

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
HOSTILE = '</script><script>window.pwned = 1</script><!-- & "q" \u2028'


def write_player(path, frames, report=None, series=None, overlays=None, **kw):
    first = frames[0]
    w = HtmlPlayerWriter(str(path), width=first.width, height=first.height, fps=kw.pop("fps", 24), **kw)
    for i, f in enumerate(frames):
        w.add(f.number, to_svg(f), None if overlays is None else overlays[i])
    w.close(report, series)
    return path.read_bytes()


def records(page: str) -> list[dict]:
    return [
        json.loads(m)
        for m in re.findall(r'<script type="application/json" class="ib-frame">(.*?)</script>', page)
    ]


# ---- the file ------------------------------------------------------------------------------


def test_same_calls_give_the_same_bytes(tmp_path):
    frames = [frame(n) for n in range(4)]
    series = {"gap": [0.0, 0.5, float("nan"), 2.0]}
    a = write_player(tmp_path / "a.html", frames, {"constraints": []}, series, title="t")
    b = write_player(tmp_path / "b.html", frames, {"constraints": []}, series, title="t")
    assert a == b
    assert a.startswith(b"<!DOCTYPE html>") and a.endswith(b"</html>\n")
    a.decode("ascii")  # everything non-ASCII is escaped


def test_works_offline_nothing_is_loaded(tmp_path):
    page = write_player(tmp_path / "index.html", [frame(0)]).decode()
    assert "default-src 'none'" in page  # the CSP forbids every fetch
    assert not re.search(r"\s(src|href)\s*=", page)
    assert not re.search(r"url\((?!#)", page)
    assert set(re.findall(r"https?://[^\s\"'<>\\]+", page)) <= {
        "http://www.w3.org/2000/svg",
        "http://www.w3.org/1999/xlink",
        "http://www.w3.org/2001/xml-events",
    }


def test_json_in_html_cannot_end_the_script():
    text = json_for_html({HOSTILE: [HOSTILE, "σ"]})
    assert not set(text) & set("<>&\u2028\u2029") and text.isascii()
    assert json.loads(text) == {HOSTILE: [HOSTILE, "σ"]}


def test_hostile_names_and_title_stay_text(tmp_path):
    report = {"constraints": [{"name": HOSTILE, "kind": "point", "verdict": "violated", "parts": []}]}
    page = write_player(
        tmp_path / "index.html", [frame(0), frame(1)], report, {HOSTILE: [0, 1]}, title=HOSTILE
    )
    text = page.decode()
    assert text.count("<script") == text.count("</script>") == 2 + 1 + 1 + 1  # frames, meta, data, main
    assert "</script><script>window.pwned" not in text
    assert (
        "<title>&lt;/script&gt;&lt;script&gt;window.pwned = 1&lt;/script&gt;&lt;!-- &amp; &quot;q&quot;"
        in text
    )


def test_frames_stream_to_a_temporary_and_held_drawings_are_written_once(tmp_path):
    target = tmp_path / "index.html"
    w = HtmlPlayerWriter(str(target), width=64, height=48, fps=12)
    svg = to_svg(frame(0))
    for n in range(3):
        w.add(n, svg, "<svg xmlns='http://www.w3.org/2000/svg'/>")
    w.add(3, to_svg(frame(3)), duration=2)
    assert not target.exists() and len(list(tmp_path.iterdir())) == 1  # the temporary
    w.close({}, {"c": [1, 2, 3, 4, 5]})
    assert [p.name for p in tmp_path.iterdir()] == ["index.html"]
    recs = records(target.read_text())
    assert [(r["n"], r["d"], "svg" in r, "ov" in r, "ovsame" in r) for r in recs] == [
        (0, 1, True, True, False),
        (1, 1, False, False, True),
        (2, 1, False, False, True),
        (3, 2, True, False, False),
    ]
    assert recs[0]["svg"] == svg


def test_memory_stays_flat_in_the_number_of_frames(tmp_path):
    """Each record goes to the file when added: the peak is one frame's text, not all of them."""
    svgs = [to_svg(frame(n, width=400, height=300)) for n in range(8)]
    padding = "<!-- " + "x" * 50_000 + " -->"  # 50 kB a frame, 10 MB in all
    w = HtmlPlayerWriter(str(tmp_path / "index.html"), width=400, height=300, fps=24)
    tracemalloc.start()
    try:
        for n in range(200):
            w.add(n, svgs[n % 8].replace("</svg>", padding + str(n) + "</svg>"))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    w.close()
    assert (tmp_path / "index.html").stat().st_size > 200 * 50_000
    assert peak < 2_000_000


def test_out_of_order_frames_and_wrong_series_are_refused_and_nothing_is_written(tmp_path):
    target = tmp_path / "index.html"
    w = HtmlPlayerWriter(str(target), width=64, height=48, fps=24, first_frame=5)
    with pytest.raises(ValueError, match="frame 4 added as the first frame, expected frame 5"):
        w.add(4, to_svg(frame(4)))
    w.add(5, to_svg(frame(5)))
    with pytest.raises(ValueError, match="frame 7 added after frame 5, expected frame 6"):
        w.add(7, to_svg(frame(7)))
    with pytest.raises(ValueError, match="series 'gap' has 2 values for 1 frames"):
        w.close({}, {"gap": [0.0, 1.0]})
    assert list(tmp_path.iterdir()) == []


def test_no_frames_is_an_error_and_abort_leaves_the_old_file(tmp_path):
    target = tmp_path / "index.html"
    target.write_text("old")
    with pytest.raises(RenderError, match="no frames to write"):
        HtmlPlayerWriter(str(target), width=8, height=8, fps=24).close()
    with HtmlPlayerWriter(str(target), width=8, height=8, fps=24) as w:
        w.add(0, "<svg/>")
        w.abort()
    with pytest.raises(ZeroDivisionError), HtmlPlayerWriter(str(target), width=8, height=8, fps=24) as w:
        w.add(0, "<svg/>")
        1 / 0  # noqa: B018
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["index.html"]
    with pytest.raises(ValueError, match="fps must be a positive number"):
        HtmlPlayerWriter(str(target), width=8, height=8, fps=float("nan"))


def test_add_frame_writes_the_svg_files_text(tmp_path):
    w = HtmlPlayerWriter(str(tmp_path / "index.html"), width=64, height=48, fps=24)
    w.add_frame(frame(0), overlay=frame(0))
    with pytest.raises(ValueError, match="frame 1 is 32×48, the player 64×48"):
        w.add_frame(frame(1, width=32))
    w.close()
    (rec,) = records((tmp_path / "index.html").read_text())
    assert rec["svg"] == rec["ov"] == to_svg(frame(0))


def test_player_files_are_package_data():
    """A wheel carries the page, style sheet and script (a plain install has no source tree)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    globs = project["tool"]["setuptools"]["package-data"]["inbetween_cli.anim"]
    player = ROOT / "inbetween_cli" / "anim" / "player"
    files = sorted(p.name for p in player.iterdir() if p.is_file())
    assert files == ["player.css", "player.html", "player.js"]
    assert all(any(fnmatch(f"player/{f}", g) for g in globs) for f in files)


# ---- the page in Chromium ------------------------------------------------------------------

K = 3  # the frame compared with our PNG


@pytest.fixture(scope="module")
def browser():
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not os.path.exists(p)]
    if missing:
        pytest.skip(
            f"needs Debian's chromium and chromium-driver ({', '.join(missing)} missing): "
            "apt-get install -y chromium chromium-driver (.ci/run does)"
        )
    webdriver = pytest.importorskip("selenium.webdriver", reason="needs selenium (the dev extra)")
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="inbetween-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        "--force-device-scale-factor=1",
        "--hide-scrollbars",
        "--window-size=1400,1000",
        f"--user-data-dir={profile}",
    ):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def render(out: Path, *args: str) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "inbetween_cli", "render", "samples/mickey.yaml", "-o", str(out)]
        + ["--frames", "0:5", "-j", "1", "-q", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "INBETWEEN_NO_FSYNC": "1"},
    )
    assert done.returncode in (0, 1), done.stderr  # 1: mickey's head-area is violated


@pytest.fixture(scope="module")
def mickey(tmp_path_factory):
    """Frames 0-5 of mickey.yaml as SVG and PNG, the overlay frames, and index.html of them."""
    base = tmp_path_factory.mktemp("mickey")
    render(base / "clean", "--format", "svg,png")
    render(base / "review", "--format", "svg", "--overlay")
    review = base / "review" / "overlay" if (base / "review" / "overlay").is_dir() else base / "review"
    report = json.loads((base / "clean" / "report.json").read_text())
    names = [c["name"] for c in report["constraints"]]
    series = {names[0]: [1e-15 * (1 + n % 3) for n in range(6)], names[1]: [0.02 * n for n in range(6)]}
    w = HtmlPlayerWriter(str(base / "index.html"), width=640, height=480, fps=24, title="mickey.yaml")
    for n in range(6):
        svg = (base / "clean" / f"frame_{n:04d}.svg").read_text()
        w.add(n, svg, (review / f"frame_{n:04d}.svg").read_text())
    w.close(report, series)
    return base


def errors(driver) -> list[dict]:
    return [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]


def shot(driver) -> np.ndarray:
    png = driver.find_element("id", "stage").screenshot_as_png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


@pytest.fixture
def page(browser, mickey):
    browser.get((mickey / "index.html").as_uri())
    return browser


def frame_number(driver) -> str:
    return driver.find_element("id", "frame-number").text


def test_loads_without_console_errors_and_shows_frame_0(page):
    assert errors(page) == []
    assert frame_number(page) == "0"
    assert page.find_element("id", "frame-time").text == "0.000 s"
    assert page.execute_script("return inbetweenPlayer.count") == 6
    assert page.execute_script("return document.querySelectorAll('#stage > svg.frame path').length") == 2
    panels = page.find_elements("css selector", "#constraints .constraint")
    assert [p.get_attribute("class") for p in panels] == ["constraint guaranteed", "constraint violated"]
    assert "linear: head's area can change between keys" in panels[1].text
    assert len(page.find_elements("css selector", "#constraints svg.chart line.tol")) == 2


def test_arrow_right_steps_to_frame_1(page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    before = shot(page)
    ActionChains(page).send_keys(Keys.ARROW_RIGHT).perform()
    assert frame_number(page) == "1"
    assert page.find_element("id", "frame-time").text == f"{1 / 24:.3f} s"
    assert (shot(page) != before).any()
    ActionChains(page).send_keys(Keys.ARROW_LEFT).perform()
    assert frame_number(page) == "0"


def test_onion_skin_and_overlay_toggles_change_the_picture(page):
    page.execute_script(f"inbetweenPlayer.show({K})")
    plain = shot(page)
    page.find_element("id", "onion").click()
    onion = shot(page)
    ghosts = page.find_elements("css selector", "#stage > svg.ghost")
    assert sorted(g.get_attribute("data-drawing") for g in ghosts) == ["1", "2", "4", "5"]
    assert (onion != plain).any()
    page.find_element("id", "onion").click()
    assert (shot(page) == plain).all()
    page.find_element("id", "overlay").click()
    assert (shot(page) != plain).any()
    assert page.find_elements("css selector", "#stage > svg.overlay")
    assert errors(page) == []


def test_clicking_a_chart_point_jumps_to_that_frame(page):
    point = page.find_elements("css selector", "#constraints svg.chart")[1].find_element(
        "css selector", 'circle.pt[data-index="4"]'
    )
    point.click()
    assert frame_number(page) == "4"
    assert page.find_element("id", "scrub").get_attribute("value") == "4"


def test_frame_k_looks_like_our_png_of_frame_k(page, mickey):
    page.execute_script(f"inbetweenPlayer.show({K})")
    browser_pixels = shot(page)
    ours = np.asarray(Image.open(mickey / "clean" / f"frame_{K:04d}.png").convert("RGB"), dtype=np.int16)
    assert browser_pixels.shape == ours.shape == (480, 640, 3)
    # the two rasterisers differ only in anti-aliasing along the edges
    assert np.abs(browser_pixels - ours).mean() < 2


def test_hostile_names_stay_text_in_the_page(browser, tmp_path):
    report = {
        "constraints": [
            {
                "name": HOSTILE,
                "kind": "<b>k</b>",
                "verdict": "violated",
                "parts": [
                    {
                        "label": "<i>l</i>",
                        "verdict": "violated",
                        "criteria": {"linear": {"ok": False, "reason": HOSTILE}},
                    }
                ],
            }
        ]
    }
    write_player(tmp_path / "index.html", [frame(0), frame(1)], report, {HOSTILE: [0.0, 1.0]}, title=HOSTILE)
    browser.get((tmp_path / "index.html").as_uri())
    assert errors(browser) == []
    assert browser.execute_script("return window.pwned") is None
    assert browser.find_element("css selector", "#constraints .name").get_property("textContent") == HOSTILE
    assert browser.title.startswith("</script><script>")
    assert not browser.find_elements("css selector", "#constraints b, #constraints i")


def test_onion_skin_ghosts_drawings_not_frames_and_play_advances(browser, tmp_path):
    """On twos, the neighbours of frame 4 are the drawings of frames 2 and 6, each shown for 2 frames."""
    from selenium.webdriver.support.ui import WebDriverWait

    target = tmp_path / "index.html"
    w = HtmlPlayerWriter(str(target), width=64, height=48, fps=24)
    for n in range(0, 8, 2):
        w.add(n, to_svg(frame(n, on=2)), duration=2)
    w.close()
    browser.get(target.as_uri())
    assert errors(browser) == []
    assert browser.execute_script("return inbetweenPlayer.numbers") == list(range(8))
    browser.execute_script("inbetweenPlayer.show(5)")
    browser.find_element("id", "onion-n").clear()
    browser.find_element("id", "onion-n").send_keys("1")
    browser.find_element("id", "onion").click()
    ghosts = browser.find_elements("css selector", "#stage > svg.ghost")
    assert sorted((g.get_attribute("data-drawing"), g.get_attribute("class")) for g in ghosts) == [
        ("2", "ghost prev"),
        ("6", "ghost next"),
    ]
    browser.find_element("id", "play").click()
    WebDriverWait(browser, 30).until(lambda d: frame_number(d) != "5")
    browser.find_element("id", "play").click()
    assert browser.find_element("id", "play").get_attribute("aria-label") == "play"
