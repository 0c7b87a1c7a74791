"""Rendering: a neutral :class:`~.frame.Frame` description, and writers for SVG and PNG."""
