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

Several renders share one executor through :meth:`Executor.in_turn` (``inbetween
SCENE... -o DIR``): each render runs on a thread of this process, the next one starting
as soon as the one before has queued all its blocks, and every render's blocks take
their turn in one window of ``WINDOW × workers`` blocks in flight, so the workers do not
wait at a scene's end while the next scene's blocks are there to run.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import shutil
import signal
import tempfile
import threading
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import CancelledError, Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, TypeVar

from . import __version__
from .errors import RenderError

S = TypeVar("S")
B = TypeVar("B")
R = TypeVar("R")
T = TypeVar("T")

#: Blocks in flight per worker (submitted and not yet handed back in order).
WINDOW = 2
#: Seconds to wait for a Dask scheduler before giving up (``--scheduler-timeout``).
CONNECT_TIMEOUT = 10.0
#: Times a Dask task is run again after it raised (a lost worker's tasks are re-run by the scheduler).
RETRIES = 3
#: How to install the Dask extra.
INSTALL_DASK = "pip install 'inbetween[dask]'"
#: States a worker of a shared pool keeps (the renders of a few scenes at once; others are read again).
KEEP_STATES = 4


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

    def in_turn(self, tasks: Sequence[Callable[[], T]]) -> Iterator[tuple[T | None, Exception | None]]:
        """Run ``tasks`` (renders that call :meth:`in_order`) overlapping; their outcomes in order."""
        ...

    def close(self) -> None:
        """Release the executor's resources (a pool's processes, a Dask client's connection)."""
        ...


class _Turns:
    """The window and the turns that several renders on threads share (base of the executors).

    ``_free`` blocks may still be submitted (``WINDOW × workers`` in all); a render
    holding none waits for one, a render holding some takes one only if it is free
    (else it hands back its oldest result first), so no render waits while holding
    blocks another needs. ``_queued`` counts the :meth:`_ordered` calls that have
    submitted every block: :meth:`in_turn` starts the next task at each.
    """

    workers: int

    def _init_turns(self) -> None:
        self._turn = threading.Condition()
        self._size = WINDOW * max(1, self.workers)
        self._free = self._size
        self._queued = 0
        self._interrupted = False
        self._threads: list[threading.Thread] = []

    def _resize(self, workers: int) -> None:
        """A new number of workers (a Dask cluster that grew or shrank): the window follows."""
        with self._turn:
            self.workers = max(1, workers)
            size = WINDOW * self.workers
            self._free += size - self._size
            self._size = size
            self._turn.notify_all()

    def _take(self, wait: bool) -> bool:
        """One block of the window: ``False`` if none is free and not ``wait``.

        Raises
        ------
        KeyboardInterrupt
            :meth:`interrupt` was called (Ctrl-C in the thread that runs :meth:`in_turn`).
        """
        with self._turn:
            while True:
                if self._interrupted:
                    raise KeyboardInterrupt
                if self._free > 0:
                    self._free -= 1
                    return True
                if not wait:
                    return False
                self._turn.wait()

    def _give(self, n: int = 1) -> None:
        with self._turn:
            self._free += n
            self._turn.notify_all()

    def _mark_queued(self) -> None:
        with self._turn:
            self._queued += 1
            self._turn.notify_all()

    def _ordered(
        self,
        submit: Callable[[B], Any],
        result: Callable[[Any], R],
        cancel: Callable[[list[Any]], None],
        blocks: Sequence[B],
    ) -> Iterator[R]:
        """Submit ``blocks`` in turn within the shared window; their results in block order.

        ``submit(block)`` gives a future, ``result(future)`` waits for its value and
        ``cancel(futures)`` cancels those still out when the caller stops early.
        """
        pending: deque[Any] = deque()
        queued = False
        submitted = 0
        try:
            while submitted < len(blocks) or pending:
                while submitted < len(blocks) and self._take(wait=not pending):
                    pending.append(submit(blocks[submitted]))
                    submitted += 1
                if submitted == len(blocks) and not queued:
                    queued = True
                    self._mark_queued()
                try:
                    value = result(pending[0])
                except CancelledError:
                    if self._interrupted:
                        raise KeyboardInterrupt from None
                    raise
                if self._interrupted:
                    raise KeyboardInterrupt
                pending.popleft()
                self._give()
                yield value
        finally:
            if pending:
                cancel(list(pending))
                self._give(len(pending))
            if not queued:  # stopped early: the next render may start
                self._mark_queued()

    def interrupt(self) -> None:
        """Stop every render of :meth:`in_turn`: waits for the window raise ``KeyboardInterrupt``."""
        with self._turn:
            self._interrupted = True
            self._turn.notify_all()

    def in_turn(self, tasks: Sequence[Callable[[], T]]) -> Iterator[tuple[T | None, Exception | None]]:
        """Run ``tasks`` overlapping, each on a thread; yield their outcomes in the order of ``tasks``.

        A task is a render that submits its blocks through :meth:`in_order`: task
        ``i + 1`` starts as soon as task ``i`` has submitted all its blocks (or ended),
        so the next render's blocks queue while the last ones of the render before run.
        Each outcome is ``(value, None)`` or ``(None, exception)`` (an ``Exception``
        the task raised). With one worker (blocks run here) or one task, the tasks
        run one after another in this thread.

        Ctrl-C here (``KeyboardInterrupt``) stops every render at its next block
        (the blocks running finish, the others are cancelled), waits until each has
        left its output folder as an interrupted render does, and is raised again.
        """
        if self.workers <= 1 or len(tasks) <= 1:
            for task in tasks:
                try:
                    yield task(), None
                except Exception as err:
                    yield None, err
            return
        outcomes: dict[int, tuple[T | None, Exception | None]] = {}
        ended: set[int] = set()

        def run(i: int, task: Callable[[], T]) -> None:
            outcome: tuple[T | None, Exception | None]
            try:
                outcome = (task(), None)
            except Exception as err:
                outcome = (None, err)
            except BaseException:  # KeyboardInterrupt from interrupt(): in_turn raises its own
                outcome = (None, RenderError("the render was interrupted"))
            with self._turn:
                outcomes[i] = outcome
                ended.add(i)
                self._turn.notify_all()

        started = handed = 0
        mark = 0  # _queued when the last task started
        try:
            while handed < len(tasks):
                with self._turn:
                    while True:
                        ready = handed in outcomes
                        can_start = started < len(tasks) and (
                            started == 0 or started - 1 in ended or self._queued > mark
                        )
                        if ready or can_start:
                            break
                        self._turn.wait()
                    if can_start:
                        mark = self._queued
                        outcome = None
                    else:
                        outcome = outcomes.pop(handed)
                if can_start:
                    thread = threading.Thread(
                        target=run, args=(started, tasks[started]), name=f"inbetween-render-{started}"
                    )
                    thread.daemon = True
                    self._threads.append(thread)
                    thread.start()
                    started += 1
                    continue
                assert outcome is not None
                handed += 1
                yield outcome
        except BaseException:
            self.interrupt()
            self._join()
            raise

    def _join(self) -> None:
        """Wait for every render thread of :meth:`in_turn` to end."""
        for thread in self._threads:
            thread.join()
        self._threads.clear()


_WORKER: tuple[Callable[[Any, Any], Any], Any] | None = None
_STATES: dict[int, Any] = {}


def _init_worker(fn: Callable[[Any, Any], Any], state: Any) -> None:
    """Worker set-up: the block function and its state; Ctrl-C is the parent's to handle."""
    global _WORKER
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER = (fn, state)


def _worker_block(block: Any) -> Any:
    assert _WORKER is not None
    fn, state = _WORKER
    return fn(state, block)


def _init_shared_worker() -> None:
    """A shared pool's worker: Ctrl-C is the parent's to handle."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _shared_block(fn: Callable[[Any, Any], Any], token: int, path: str, block: Any) -> Any:
    """``fn(state, block)`` in a shared pool's worker, the state read from ``path`` once per worker.

    The worker keeps the :data:`KEEP_STATES` latest states (``token`` grows with each
    render); an older one is read again if it is needed again.
    """
    state = _STATES.get(token)
    if state is None:
        with open(path, "rb") as fh:
            state = pickle.load(fh)
        _STATES[token] = state
        while len(_STATES) > KEEP_STATES:
            del _STATES[min(_STATES)]
    return fn(state, block)


def _ready() -> None:
    """A no-op task: the pool's processes have started."""


class LocalExecutor(_Turns):
    """Blocks on this machine: run here one after another (``jobs`` = 1) or in ``jobs`` processes.

    Without ``shared``, each :meth:`in_order` call makes a pool of its own and the
    state goes to each worker process once, at its start (shared under the ``fork``
    start ``method``, else pickled; see :func:`~inbetween_cli.pipeline.start_method`).
    With ``shared`` (several renders in one command, :meth:`in_turn`), one pool serves
    every call until :meth:`close`: its processes start here, and each call's state is
    pickled once into a file of a temporary folder that each worker reads once. At most
    ``2 × jobs`` blocks are in flight (in all, when shared).
    """

    remote = False

    def __init__(self, jobs: int = 1, method: str | None = None, shared: bool = False) -> None:
        self.workers = max(1, jobs)
        self.method = method
        self.shared = shared
        self._init_turns()
        self._pool: ProcessPoolExecutor | None = None
        self._folder: str | None = None
        self._tokens = 0
        if shared and self.workers > 1:
            context = multiprocessing.get_context(method)
            self._pool = ProcessPoolExecutor(
                self.workers, mp_context=context, initializer=_init_shared_worker
            )
            # every process starts now, from this thread (under fork: before any render thread runs)
            for future in [self._pool.submit(_ready) for _ in range(self.workers)]:
                future.result()
            self._folder = tempfile.mkdtemp(prefix="inbetween-states-")

    def in_order(self, fn: Callable[[S, B], R], state: S, blocks: Sequence[B]) -> Iterator[R]:
        """``fn(state, block)`` for every block, in order: here, in the shared pool, or in a pool made for this call."""
        if self._pool is not None:
            yield from self._in_shared_pool(fn, state, blocks)
            return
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

    def _in_shared_pool(self, fn: Callable[[S, B], R], state: S, blocks: Sequence[B]) -> Iterator[R]:
        pool, folder = self._pool, self._folder
        assert pool is not None and folder is not None
        if not blocks:
            self._mark_queued()
            return
        with self._turn:
            self._tokens += 1
            token = self._tokens
        path = os.path.join(folder, f"state-{token}.pickle")
        with open(path, "wb") as fh:
            pickle.dump(state, fh, protocol=pickle.HIGHEST_PROTOCOL)

        def submit(block: B) -> Future[R]:
            return pool.submit(_shared_block, fn, token, path, block)

        def result(future: Future[R]) -> R:
            try:
                return future.result()
            except BrokenProcessPool as err:
                raise RenderError(f"a worker process ended unexpectedly: {err}") from None

        def cancel(futures: list[Future[R]]) -> None:
            for future in futures:
                future.cancel()

        try:
            yield from self._ordered(submit, result, cancel, blocks)
        finally:
            try:
                os.unlink(path)
            except OSError:  # a worker still has it open (Windows): the folder goes at close()
                pass

    def close(self) -> None:
        """Stop the shared pool's processes and remove its states' folder (nothing else to release)."""
        if self._threads:
            self.interrupt()
            self._join()
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


def _installed_version() -> str:
    """The ``inbetween`` version a Dask worker has installed (run there by :meth:`DaskExecutor.connect`)."""
    from inbetween_cli import __version__ as installed

    return installed


class DaskExecutor(_Turns):
    """The workers of a Dask distributed cluster, through ``client``.

    Each call of :meth:`in_order` scatters the state to every worker once
    (``broadcast=True``) and submits one task per block, at most ``WINDOW × workers``
    at a time (in all, for the renders of :meth:`in_turn`), handed on in block order,
    each with ``retries`` re-runs if it raises; tasks of a worker that is lost are
    re-run elsewhere by the scheduler. When the caller stops early (Ctrl-C, a failed
    write), the futures still out are cancelled.
    """

    remote = True

    def __init__(self, client: Any, retries: int = RETRIES) -> None:
        self.client = client
        self.retries = retries
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))
        self._init_turns()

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
        if not blocks:
            self._mark_queued()
            return
        client = self.client
        self._resize(len(client.scheduler_info().get("workers", {})))
        shared = client.scatter(state, broadcast=True, hash=False)

        def submit(block: B) -> Any:
            return client.submit(fn, shared, block, retries=self.retries, pure=False)

        def result(future: Any) -> R:
            try:
                value: R = future.result()
            except (RenderError, CancelledError):
                raise
            except Exception as err:  # KilledWorker (lost too often), ...
                raise RenderError(f"a Dask task failed: {type(err).__name__}: {err}") from None
            future.release()
            return value

        try:
            yield from self._ordered(submit, result, client.cancel, blocks)
        finally:
            client.cancel([shared])

    def close(self) -> None:
        """Close the client's connection to the scheduler (the cluster keeps running)."""
        if self._threads:
            self.interrupt()
            self._join()
        self.client.close()
