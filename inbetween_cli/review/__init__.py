"""Review pictures: onion skin (:mod:`.onion`) and contact sheets (:mod:`.sheet`).

Both work on neutral :class:`~inbetween_cli.render.frame.Frame` objects and draw with
the render package's rasteriser; nothing here prints or picks exit codes.
"""
