"""Where the blocks of a render run: in this process, in worker processes, or on a Dask cluster.

Every executor takes a block function, the state every block needs and the blocks,
and yields the blocks' results **in block order**, with a bounded number of blocks in
flight, so the caller (:func:`~inbetween_cli.pipeline.render`) records them in frame
order and its memory stays flat. No printing here; problems raise
:class:`~inbetween_cli.errors.RenderError`.

- :class:`LocalExecutor` (``--executor local``, the default): one process, or ``jobs``
  worker processes of this machine that write their files into the output folder.
- :class:`DaskExecutor` (``--executor dask``): the workers of an existing Dask
  distributed cluster. The state is scattered to every worker once; each task returns
  its files' bytes and this process writes them (:attr:`Executor.remote`), so the
  workers need no access to the output folder, only the same ``inbetween`` installed.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any, Protocol, TypeVar

from . import __version__
from .errors import RenderError

S = TypeVar("S")
B = TypeVar("B")
R = TypeVar("R")

#: Blocks in flight per worker (submitted and not yet handed back in order).
WINDOW = 2
#: Seconds to wait for a Dask scheduler before giving up (``--scheduler-timeout``).
CONNECT_TIMEOUT = 10.0
#: Times a Dask task is run again after it raised (a lost worker's tasks are re-run by the scheduler).
RETRIES = 3
#: How to install the Dask extra.
INSTALL_DASK = "pip install 'inbetween[dask]'"


class Executor(Protocol):
    """Runs the blocks of a render and yields their results in block order.

    Attributes
    ----------
    workers : int
        Blocks that run at the same time (1: one block after another, here).
    remote : bool
        The blocks run where the output folder may not be: the block function must
        return the files' bytes, and the caller writes them.
    """

    workers: int
    remote: bool

    def in_order(self, fn: Callable[[S, B], R], state: S, blocks: Sequence[B]) -> Iterator[R]:
        """``fn(state, block)`` for every block, yielded in the order of ``blocks``."""
        ...

    def close(self) -> None:
        """Release the executor's resources (a Dask client's connection)."""
        ...


_WORKER: tuple[Callable[[Any, Any], Any], Any] | None = None


def _init_worker(fn: Callable[[Any, Any], Any], state: Any) -> None:
    """Worker set-up: the block function and its state; Ctrl-C is the parent's to handle."""
    global _WORKER
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER = (fn, state)


def _worker_block(block: Any) -> Any:
    assert _WORKER is not None
    fn, state = _WORKER
    return fn(state, block)


class LocalExecutor:
    """Blocks on this machine: run here one after another (``jobs`` = 1) or in ``jobs`` processes.

    The state goes to each worker process once, at its start (shared under the
    ``fork`` start ``method``, else pickled; see
    :func:`~inbetween_cli.pipeline.start_method`). At most ``2 × jobs`` blocks are in
    flight.
    """

    remote = False

    def __init__(self, jobs: int = 1, method: str | None = None) -> None:
        self.workers = max(1, jobs)
        self.method = method

    def in_order(self, fn: Callable[[S, B], R], state: S, blocks: Sequence[B]) -> Iterator[R]:
        """``fn(state, block)`` for every block, in order: here, or in a pool made for this call."""
        if self.workers <= 1 or len(blocks) <= 1:
            for block in blocks:
                yield fn(state, block)
            return
        context = multiprocessing.get_context(self.method)
        with ProcessPoolExecutor(
            self.workers, mp_context=context, initializer=_init_worker, initargs=(fn, state)
        ) as pool:
            pending: deque[Future[R]] = deque()
            try:
                for block in blocks:
                    pending.append(pool.submit(_worker_block, block))
                    if len(pending) >= WINDOW * self.workers:
                        yield pending.popleft().result()
                while pending:
                    yield pending.popleft().result()
            except BaseException:
                for future in pending:
                    future.cancel()
                raise

    def close(self) -> None:
        """Nothing to release: each call's pool is closed when it ends."""


def _installed_version() -> str:
    """The ``inbetween`` version a Dask worker has installed (run there by :meth:`DaskExecutor.connect`)."""
    from inbetween_cli import __version__ as installed

    return installed


class DaskExecutor:
    """The workers of a Dask distributed cluster, through ``client``.

    Each call of :meth:`in_order` scatters the state to every worker once
    (``broadcast=True``) and submits one task per block, at most ``WINDOW × workers``
    at a time (taken back with ``as_completed``, handed on in block order), each with
    ``retries`` re-runs if it raises; tasks of a worker that is lost are re-run
    elsewhere by the scheduler. When the caller stops early (Ctrl-C, a failed write),
    the futures still out are cancelled.
    """

    remote = True

    def __init__(self, client: Any, retries: int = RETRIES) -> None:
        self.client = client
        self.retries = retries
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))

    @classmethod
    def connect(cls, address: str | None, timeout: float = CONNECT_TIMEOUT) -> DaskExecutor:
        """A client of the scheduler at ``address`` (else ``DASK_SCHEDULER_ADDRESS``), waiting at most ``timeout`` s.

        Raises
        ------
        RenderError
            ``distributed`` is not installed, no address is given, the scheduler
            cannot be reached in time, it has no workers, or a worker runs another
            version of ``inbetween``.
        """
        try:
            from distributed import Client
        except ImportError:
            raise RenderError(f"--executor dask needs Dask distributed: {INSTALL_DASK}") from None
        address = address or os.environ.get("DASK_SCHEDULER_ADDRESS")
        if not address:
            raise RenderError(
                "--executor dask needs the scheduler's address: --scheduler tcp://HOST:PORT "
                "or DASK_SCHEDULER_ADDRESS"
            )
        try:
            client = Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as err:
            raise RenderError(
                f"cannot reach the Dask scheduler at {address} within {timeout:g} s: {err}"
            ) from None
        try:
            client.wait_for_workers(1, timeout=timeout)
            versions = client.run(_installed_version)
        except (OSError, TimeoutError) as err:
            client.close()
            raise RenderError(
                f"the Dask scheduler at {address} has no workers within {timeout:g} s: {err}"
            ) from None
        other = {w: v for w, v in versions.items() if v != __version__}
        if other:
            client.close()
            worker, version = sorted(other.items())[0]
            raise RenderError(
                f"Dask worker {worker} runs inbetween {version}, this is {__version__}: "
                "install the same version on every worker"
            )
        return cls(client)

    def in_order(self, fn: Callable[[S, B], R], state: S, blocks: Sequence[B]) -> Iterator[R]:
        """``fn(state, block)`` for every block on the cluster's workers, handed back in order."""
        from distributed import as_completed

        if not blocks:
            return
        client = self.client
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))
        window = WINDOW * self.workers
        shared = client.scatter(state, broadcast=True, hash=False)
        futures: dict[Any, int] = {}
        done: dict[int, R] = {}
        submitted = handed = 0
        running = as_completed(loop=client.loop)

        def submit() -> None:
            nonlocal submitted
            future = client.submit(fn, shared, blocks[submitted], retries=self.retries, pure=False)
            futures[future] = submitted
            running.add(future)
            submitted += 1

        try:
            while submitted < len(blocks) and submitted - handed < window:
                submit()
            for future in running:
                index = futures.pop(future)
                try:
                    done[index] = future.result()
                except RenderError:
                    raise
                except Exception as err:  # KilledWorker (lost too often), a cancelled task, ...
                    raise RenderError(f"a Dask task failed: {type(err).__name__}: {err}") from None
                future.release()
                while handed in done:
                    result = done.pop(handed)
                    handed += 1
                    if submitted < len(blocks):
                        submit()
                    yield result
        finally:
            if futures:
                client.cancel(list(futures))
            client.cancel([shared])

    def close(self) -> None:
        """Close the client's connection to the scheduler (the cluster keeps running)."""
        self.client.close()
