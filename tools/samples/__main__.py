"""``python -m tools.samples [--check] [NAME ...]``: write the samples (or list the stale ones).

With ``--check`` nothing is written; the exit status is 1 when a committed sample
differs from what its generator makes.
"""

from __future__ import annotations

import sys

from . import SAMPLES, SAMPLES_DIR, generate


def main(argv: list[str]) -> int:
    """Write (or check) the samples named in ``argv``, all by default."""
    check = "--check" in argv
    names = [a for a in argv if a != "--check"] or list(SAMPLES)
    unknown = [n for n in names if n not in SAMPLES]
    if unknown:
        print(f"unknown sample(s): {', '.join(unknown)}; known: {', '.join(SAMPLES)}", file=sys.stderr)
        return 2
    stale = []
    for name in names:
        path = SAMPLES_DIR / name
        text = generate(name)
        if check:
            if not path.is_file() or path.read_text(encoding="utf-8") != text:
                stale.append(name)
        else:
            path.write_text(text, encoding="utf-8")
    if stale:
        print(f"stale samples: {', '.join(stale)}: run make samples", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
