"""Every scene test runs with libyaml's C parser and with PyYAML's pure-Python parser."""

from __future__ import annotations

import pytest
import yaml

from inbetween_cli.scene import source


@pytest.fixture(autouse=True, params=["libyaml", "python"])
def yaml_parser(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """The YAML parser in use: ``libyaml`` (skipped when PyYAML lacks it) or ``python``."""
    if request.param == "libyaml":
        if not yaml.__with_libyaml__:
            pytest.skip("PyYAML was built without libyaml")
    else:
        monkeypatch.setattr(source, "_c_parser", lambda: None)
    return str(request.param)
