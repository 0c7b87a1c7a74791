"""Make the README's picture, ``docs/images/mickey-strip.png``.

Renders five frames of ``samples/mickey.yaml`` (the nose attached at a fixed parameter:
guaranteed) and of ``samples/mickey-b1.yaml`` (the parameter moves between keys: the nose
flies off) with ``--overlay``, crops them to what is drawn, and lays them out in two
labelled rows. Run from the repository root::

    .venv/bin/python tools/readme_picture.py

The frames come from the installed ``inbetween`` command; only the layout is done here,
with Pillow.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image, ImageChops, ImageDraw, ImageFont

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "images" / "mickey-strip.png"
FRAMES = (0, 12, 24, 36, 48)
ROWS = (
    ("mickey.yaml", "samples/mickey.yaml: nose attached at head(1.5) in every key: guaranteed"),
    ("mickey-b1.yaml", "samples/mickey-b1.yaml: the parameter moves between keys: violated"),
)
SCALE = 0.5
PAD = 8
LABEL = 18


def render(sample: str, folder: Path) -> list[Image.Image]:
    """Render the chosen frames of one sample as PNG with the overlay, and open them."""
    inbetween = Path(sys.executable).with_name("inbetween")
    cmd = [str(inbetween), str(ROOT / "samples" / sample), "-o", str(folder)]
    cmd += ["--format", "png", "--overlay", "--quiet", "--jobs", "1"]
    status = subprocess.run(cmd, check=False).returncode
    if status not in (0, 1):  # 1: a constraint is violated, which is the point of row two
        raise SystemExit(f"inbetween exited {status} on {sample}")
    return [Image.open(folder / f"frame_{f:04d}.png").convert("RGB") for f in FRAMES]


def main() -> None:
    """Render both rows, crop to the union of what is drawn, and save the strip."""
    with tempfile.TemporaryDirectory() as tmp:
        rows = [render(sample, Path(tmp) / sample) for sample, _ in ROWS]
    white = Image.new("RGB", rows[0][0].size, "white")
    box = None
    for image in (im for row in rows for im in row):
        b = ImageChops.difference(image, white).getbbox() or (0, 0, *image.size)
        box = (
            b if box is None else (min(box[0], b[0]), min(box[1], b[1]), max(box[2], b[2]), max(box[3], b[3]))
        )
    assert box is not None
    box = (box[0] - PAD, box[1] - PAD, box[2] + PAD, box[3] + PAD)
    cell_w = round((box[2] - box[0]) * SCALE)
    cell_h = round((box[3] - box[1]) * SCALE)
    sheet = Image.new("RGB", (cell_w * len(FRAMES), (cell_h + LABEL) * len(ROWS) + LABEL), "white")
    draw = ImageDraw.Draw(sheet)
    font = ImageFont.load_default()
    for r, ((_, label), row) in enumerate(zip(ROWS, rows, strict=True)):
        top = r * (cell_h + LABEL)
        draw.text((4, top + 3), label, fill="#222222", font=font)
        for c, image in enumerate(row):
            cell = image.crop(box).resize((cell_w, cell_h), Image.Resampling.LANCZOS)
            sheet.paste(cell, (c * cell_w, top + LABEL))
    bottom = len(ROWS) * (cell_h + LABEL)
    for c, frame in enumerate(FRAMES):
        draw.text((c * cell_w + cell_w // 2 - 20, bottom + 3), f"frame {frame}", fill="#555555", font=font)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    sheet.quantize(colors=256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(
        OUT, optimize=True
    )
    print(f"wrote {OUT.relative_to(ROOT)} ({OUT.stat().st_size:,} bytes, {sheet.width}×{sheet.height})")


if __name__ == "__main__":
    main()
