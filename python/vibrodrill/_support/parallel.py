"""The one way work fans out: a map over threads or any ``concurrent.futures.Executor`` (a process pool, dask's
``Client.get_executor()``), results stored by index, progress through tqdm, and Ctrl-C keeping what finished and
stopping, through a ``threading.Event``, the tasks still running in this process.

The solver releases the GIL, so threads run solves in parallel; results do not depend on the executor or the
number of workers because each task is a pure function of its item and lands at the item's index.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Generic, TextIO, TypeVar, Union

from .checks import count_at_least

T = TypeVar("T")
R = TypeVar("R")

#: What ``progress=`` accepts: ``None`` (the default: a bar where a person watches, that is on a terminal or in a
#: notebook, and none in a pipe or a log), ``True`` (a bar always), ``False`` (nothing), or a callable
#: ``f(done, total)`` called after every finished task.
ProgressArg = Union[bool, None, Callable[[int, int], Any]]

#: One line: ``sweep 12/40 [########......] 30.0 %  3.10 points/s  00:04<00:09  (1 failed)``.
_BAR_FORMAT = (
    "{desc} {n_fmt}/{total_fmt} [{bar:30}] {percentage:5.1f} %  {rate_noinv_fmt}  {elapsed}<{remaining}{failed}"
)

#: How often the map wakes up to redraw the bar while it waits for workers [s].
_POLL = 0.25
#: After Ctrl-C, how long the map waits for the running tasks to stop once ``cancel`` is set [s]: a task that
#: watches the event stops within milliseconds; one that does not is left to finish in the background.
CANCEL_GRACE = 1.0


def watched(stream: TextIO | None = None) -> bool:
    """Whether a person watches ``stream`` (default ``sys.stderr``): it is a terminal, or this is a Jupyter kernel
    (whose streams are pipes to the notebook)."""
    s = sys.stderr if stream is None else stream
    with contextlib.suppress(AttributeError, ValueError):
        if s.isatty():
            return True
    shell = getattr(sys.modules.get("IPython"), "get_ipython", lambda: None)()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


def _tqdm_bar(total: int, desc: str, unit: str, stream: TextIO | None) -> Any:
    """A tqdm bar that also shows the failure count (tqdm is imported only when a bar is drawn; ``tqdm.auto``
    draws a widget in a notebook with ipywidgets, text elsewhere)."""
    from tqdm.auto import tqdm  # type: ignore[import-untyped]  # tqdm ships no types

    class Bar(tqdm):
        failed = 0

        @property
        def format_dict(self) -> dict[str, Any]:
            d: dict[str, Any] = super().format_dict
            d["failed"] = f"  ({self.failed} failed)" if self.failed else ""
            return d

    return Bar(total=total, desc=desc, unit=f" {unit}", bar_format=_BAR_FORMAT, ascii=".#", file=stream,
               leave=True, dynamic_ncols=False)


class Progress:
    """Progress of ``total`` tasks: a tqdm bar (on stderr unless ``stream`` is given), a callable, or nothing.

    Parameters
    ----------
    total : int
        Number of tasks.
    progress : bool, None or callable
        ``None``: draw the bar if a person watches ``stream`` (a terminal or a notebook, :func:`watched`);
        ``True``: draw it always; ``False``: nothing; a callable: ``progress(done, total)`` at each update.
    desc : str
        The bar's first word (``"sweep"``, ``"paper"``).
    unit : str
        What a task is, for the rate (``"points"`` gives ``points/s``).
    stream : file, optional
        Where the bar goes (default ``sys.stderr``).
    """

    def __init__(self, total: int, progress: ProgressArg = None, desc: str = "", unit: str = "tasks",
                 stream: TextIO | None = None) -> None:
        if not (progress is None or isinstance(progress, bool) or callable(progress)):
            raise ValueError(f"progress = {progress!r} is out of range: must be None, True, False or "
                             "callable(done, total)")
        self.total = total
        self.done = 0
        self.failed = 0
        self._callback = None if progress is None or isinstance(progress, bool) else progress
        bar = progress is True or (progress is None and watched(stream))
        self._bar = _tqdm_bar(total, desc, unit, stream) if bar and total > 0 else None

    def update(self, done: int, failed: int = 0, final: bool = False) -> None:
        """Set the counts: ``done`` tasks finished, ``failed`` of them failed; ``final`` closes the bar."""
        if self._callback is not None and (done != self.done or final):
            self._callback(done, self.total)
        self.done, self.failed = done, failed
        if self._bar is not None:
            self._bar.failed = failed
            if done > self._bar.n:
                self._bar.update(done - self._bar.n)
            else:
                self._bar.refresh()
        if final:
            self.close()

    def step(self, failed: bool = False) -> None:
        """One more task finished (and failed, if ``failed``)."""
        self.update(self.done + 1, self.failed + int(failed))

    def close(self) -> None:
        """Draw the last state and end the bar's line (idempotent)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def check_workers(executor: Executor | None, workers: int | None) -> int:
    """The number of threads of the default pool (``os.cpu_count()`` unless given), after checking both arguments.

    Raises
    ------
    ValueError
        For ``workers`` not an integer >= 1, both given, or ``executor`` not a ``concurrent.futures.Executor``.
    """
    if executor is not None and workers is not None:
        raise ValueError(f"workers = {workers!r} is out of range: give workers or executor, not both")
    if executor is not None and not isinstance(executor, Executor):
        raise ValueError(f"executor = {executor!r} is out of range: must be a concurrent.futures.Executor")
    if workers is None:
        return os.cpu_count() or 1
    return count_at_least("workers", workers, 1)


@dataclass(frozen=True)
class Mapped(Generic[R]):
    """What :func:`parallel_map` returns.

    Attributes
    ----------
    results : list
        One entry per item, in item order; ``None`` where the map was interrupted before the item finished.
    interrupted : bool
        A ``KeyboardInterrupt`` (Ctrl-C) stopped the map.
    executor : str
        ``"serial"`` (the calling thread), or the executor's class name.
    workers : int or None
        Threads of the map's own pool (1 when serial); None for an executor that was passed in.
    """

    results: list[R | None]
    interrupted: bool
    executor: str
    workers: int | None


def parallel_map(
    fn: Callable[[T], R],
    items: Sequence[T],
    *,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg | Progress = None,
    desc: str = "",
    unit: str = "tasks",
    failed: Callable[[R], bool] | None = None,
    cancel: threading.Event | None = None,
) -> Mapped[R]:
    """``[fn(item) for item in items]`` over threads or an executor, with progress; Ctrl-C keeps what finished.

    Parameters
    ----------
    fn : callable
        A pure function of one item (module-level and picklable for a process pool or dask).
    items : sequence
        The tasks.
    executor : concurrent.futures.Executor, optional
        Where tasks run (not shut down here). Default: a ``ThreadPoolExecutor`` of ``workers`` threads, or the
        calling thread alone with one worker or one item.
    workers : int, optional
        Threads of the default pool (>= 1; default ``os.cpu_count()``). Not with ``executor``.
    progress : bool, callable or Progress
        As for :class:`Progress`; a ``Progress`` the caller made (counting work done before the map) is
        advanced but not closed.
    desc, unit : str
        The bar's label and unit, when the map makes the bar.
    failed : callable, optional
        ``failed(result)`` is true for a result to count as failed on the bar.
    cancel : threading.Event, optional
        Set when the map is interrupted, so that running tasks that watch it (``fn`` bound to the same event, as
        a sweep binds it to each point's ``simulate(cancel=...)``) stop at once; the map then waits up to
        ``CANCEL_GRACE`` seconds for them.

    Returns
    -------
    Mapped

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C, or raised by ``fn``) is not re-raised: pending tasks are cancelled, the
    results finished so far are kept, and ``Mapped.interrupted`` is True. Tasks already running are told to stop
    through ``cancel``; a task that does not watch it (or runs in another process, which an event cannot reach)
    finishes in the background and its result is dropped. Any other exception from a task cancels the pending
    ones, sets ``cancel`` too, and propagates.
    """
    n_workers = check_workers(executor, workers)
    n = len(items)
    results: list[R | None] = [None] * n
    own_bar = not isinstance(progress, Progress)
    bar = Progress(n, progress, desc, unit) if not isinstance(progress, Progress) else progress

    def store(i: int, r: R) -> None:
        results[i] = r
        bar.step(failed=bool(failed is not None and failed(r)))

    own_pool: ThreadPoolExecutor | None = None
    if executor is None and n_workers > 1 and n > 1:
        own_pool = ThreadPoolExecutor(max_workers=min(n_workers, n), thread_name_prefix="vibrodrill")
    pool: Executor | None = executor if executor is not None else own_pool
    interrupted = False
    clean_exit = False
    try:
        if pool is None:
            for i, item in enumerate(items):
                store(i, fn(item))
        else:
            pending: dict[Future[R], int] = {}
            try:
                for i, item in enumerate(items):
                    pending[pool.submit(fn, item)] = i
                while pending:
                    finished, _ = wait(pending, timeout=_POLL, return_when=FIRST_COMPLETED)
                    for f in finished:
                        store(pending.pop(f), f.result())
                    bar.update(bar.done, bar.failed)  # redraws the rate and the time left
            except BaseException:
                if cancel is not None:
                    cancel.set()
                for f in pending:
                    f.cancel()
                if cancel is not None:  # the running tasks stop within milliseconds: let them say so
                    wait([f for f in pending if not f.done()], timeout=CANCEL_GRACE)
                for f, i in pending.items():  # keep what finished meanwhile, without waiting for the rest
                    if f.done() and not f.cancelled() and f.exception() is None:
                        store(i, f.result())
                raise
        clean_exit = True
    except KeyboardInterrupt:
        if cancel is not None:
            cancel.set()
        interrupted = True
        clean_exit = True
    finally:
        if own_pool is not None:
            own_pool.shutdown(wait=clean_exit and not interrupted, cancel_futures=True)
        if own_bar:
            bar.close()
    return Mapped(
        results=results,
        interrupted=interrupted,
        executor="serial" if pool is None else type(pool).__name__,
        workers=None if executor is not None else (1 if pool is None else min(n_workers, n)),
    )
