"""``python -m inbetween_cli``."""

from .cli import main

main()
