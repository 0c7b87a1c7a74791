"""The PNG pixel tests run once per rasteriser present (:mod:`inbetween_cli.render.raster`).

Every test of the modules in :data:`PIXEL_MODULES` gets the ``raster_backend``
parameter: ``INBETWEEN_RASTER`` names the backend while it runs, so ``png.raster``
and everything drawing through it (the CLI in the same process too) use that one.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from inbetween_cli.render import raster

#: The test modules whose pictures are drawn by the rasteriser.
PIXEL_MODULES = {"test_png", "test_gaps", "test_style", "test_overlay", "test_raster"}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if metafunc.module.__name__.rsplit(".", 1)[-1] in PIXEL_MODULES:
        metafunc.parametrize("raster_backend", raster.available(), indirect=True)


@pytest.fixture(autouse=True)
def raster_backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[str | None]:
    """The backend this test draws with (``None`` outside the pixel modules: the default)."""
    name = getattr(request, "param", None)
    if name is not None:
        monkeypatch.setenv(raster.ENV, name)
    yield name
