"""``--executor dask``: a real LocalCluster (2 worker processes, loopback only) started here."""

from __future__ import annotations

import os
import signal
import socket
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from bench.stress import stress_scene
from inbetween_cli import pipeline
from inbetween_cli.cli import main
from inbetween_cli.errors import RenderError
from inbetween_cli.executors import INSTALL_DASK, DaskExecutor
from inbetween_cli.scene.model import Scene

distributed = pytest.importorskip("distributed")

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::ResourceWarning")


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",  # its HTTP server (health, metrics) on loopback too
        scheduler_kwargs={"dashboard": False},
    ) as c:
        yield c


def files(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def test_two_workers_write_the_bytes_of_a_local_render(tmp_path: Path, cluster: Any) -> None:
    scene = tmp_path / "s.json"
    scene.write_text(
        Scene.model_validate(stress_scene(n=4, k=7, frames=40, width=96, height=64)).model_dump_json()
    )
    local, remote = tmp_path / "local", tmp_path / "remote"
    runner = CliRunner()
    a = runner.invoke(main, [str(scene), "-o", str(local), "--jobs", "1", "--overlay", "-q"])
    assert a.exit_code in (0, 1), a.output
    b = runner.invoke(
        main,
        [str(scene), "-o", str(remote), "--executor", "dask", "--scheduler", cluster.scheduler_address, "-q"]
        + ["--overlay"],
    )
    assert b.exit_code == a.exit_code, b.output
    ours, theirs = files(local), files(remote)
    assert len([n for n in ours if n.startswith("frame_")]) == 80
    assert ours.keys() == theirs.keys()
    assert [n for n in ours if ours[n] != theirs[n]] == []


def test_scheduler_address_from_the_environment(
    tmp_path: Path, cluster: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    scene = Scene.model_validate(stress_scene(n=4, k=7, frames=12, width=48, height=32))
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
    executor = DaskExecutor.connect(None, 5)
    try:
        assert executor.workers == 2
        result = pipeline.render(scene, str(tmp_path / "out"), pipeline.plan(scene), executor=executor)
    finally:
        executor.close()
    one = pipeline.render(scene, str(tmp_path / "one"), pipeline.plan(scene))
    assert result.written == one.written
    assert files(tmp_path / "out") == files(tmp_path / "one")


def test_a_worker_killed_mid_render_has_its_blocks_retried(tmp_path: Path, cluster: Any) -> None:
    scene = Scene.model_validate(stress_scene(n=8, k=7, frames=160, width=320, height=180))
    job = pipeline.plan(scene, formats=("png",))
    executor = DaskExecutor.connect(cluster.scheduler_address, 5)
    killed: list[int] = []

    def progress(n: int) -> None:  # after the first block: kill one worker process outright
        if not killed:
            nanny = next(iter(cluster.workers.values()))
            pid = nanny.process.process.pid
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    try:
        result = pipeline.render(scene, str(tmp_path / "out"), job, progress=progress, executor=executor)
    finally:
        executor.close()
    assert killed
    one = pipeline.render(scene, str(tmp_path / "one"), job)
    assert result.written == one.written
    assert files(tmp_path / "out") == files(tmp_path / "one")
    # the nanny starts a new worker: the cluster is whole again for the tests after this one
    with distributed.Client(cluster.scheduler_address) as client:
        client.wait_for_workers(2, timeout=30)


def unused_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def test_an_unreachable_scheduler_exits_2_within_the_timeout(tmp_path: Path) -> None:
    scene = tmp_path / "s.json"
    scene.write_text(
        Scene.model_validate(stress_scene(n=4, k=7, frames=4, width=48, height=32)).model_dump_json()
    )
    address = f"tcp://127.0.0.1:{unused_port()}"
    start = time.monotonic()
    done = CliRunner().invoke(
        main,
        [str(scene), "-o", str(tmp_path / "out"), "--executor", "dask", "--scheduler", address]
        + ["--scheduler-timeout", "1"],
    )
    assert time.monotonic() - start < 20  # not a timing assertion: a hang would otherwise pass
    assert done.exit_code == 2, done.output
    assert f"error: cannot reach the Dask scheduler at {address} within 1 s" in done.output
    assert "Traceback" not in done.output
    assert not (tmp_path / "out").exists()


def test_without_distributed_the_error_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed raises ImportError
    with pytest.raises(RenderError, match=INSTALL_DASK.replace("[", r"\[").replace("]", r"\]")):
        DaskExecutor.connect("tcp://127.0.0.1:1", 1)
    scene = tmp_path / "s.json"
    scene.write_text(
        Scene.model_validate(stress_scene(n=4, k=7, frames=4, width=48, height=32)).model_dump_json()
    )
    done = CliRunner().invoke(main, [str(scene), "-o", str(tmp_path / "out"), "--executor", "dask"])
    assert done.exit_code == 2
    assert "pip install 'inbetween[dask]'" in done.output
    assert not (tmp_path / "out").exists()


def test_scheduler_without_the_dask_executor_is_a_usage_error(tmp_path: Path) -> None:
    done = CliRunner().invoke(main, ["s.json", "-o", str(tmp_path / "out"), "--scheduler", "tcp://h:1"])
    assert done.exit_code == 2
    assert "--scheduler needs --executor dask" in done.output


def test_many_scenes_share_the_cluster_and_write_the_bytes_of_local_renders(
    tmp_path: Path, cluster: Any
) -> None:
    scenes = []
    for name, frames in (("a", 20), ("b", 13)):
        path = tmp_path / f"{name}.json"
        path.write_text(
            Scene.model_validate(stress_scene(n=4, k=7, frames=frames, width=64, height=48)).model_dump_json()
        )
        scenes.append(path)
    out = tmp_path / "out"
    args = [*map(str, scenes), "-o", str(out), "--executor", "dask", "--scheduler", cluster.scheduler_address]
    done = CliRunner().invoke(main, [*args, "--format", "svg,png", "-q"])
    assert done.exit_code in (0, 1), done.output
    for scene in scenes:
        alone = tmp_path / f"alone-{scene.stem}"
        one = CliRunner().invoke(
            main, [str(scene), "-o", str(alone), "--jobs", "1", "--format", "svg,png", "-q"]
        )
        assert one.exit_code == done.exit_code
        assert files(out / scene.stem) == files(alone)
