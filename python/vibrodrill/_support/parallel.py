"""The one way work fans out: a map over threads or any ``concurrent.futures.Executor`` (a process pool, dask's
``Client.get_executor()``), results stored by index, progress through tqdm, and Ctrl-C keeping what finished and
stopping the tasks still running in this process.

Stopping reaches through nesting: every task of a map runs under the map's :class:`CancelToken`, held in a context
variable of the thread that runs it; ``simulate`` polls the token of the map it runs in (:func:`watched`), and a
map started inside a task makes its token a child of that one. Setting any level's token stops every run below it.

The solver releases the GIL, so threads run solves in parallel; results do not depend on the executor or the
number of workers because each task is a pure function of its item and lands at the item's index.
"""

from __future__ import annotations

import contextlib
import functools
import os
import sys
import threading
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ThreadPoolExecutor, wait
from contextvars import ContextVar
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Generic, Protocol, TextIO, TypeVar, Union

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
#: After an interrupt, how long the map waits for its running tasks to stop once its token is set [s]: a run
#: polls the token about every 10 ms; a task that ignores it is left to finish in the background.
CANCEL_GRACE = 1.0


def person_watches(stream: TextIO | None = None) -> bool:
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


def check_progress(progress: Any) -> ProgressArg:
    """``progress`` if it is ``None``, ``True``, ``False`` or a callable ``f(done, total)``: checked before any work,
    also by the entry points that draw their bar only after a first solve."""
    if not (progress is None or isinstance(progress, bool) or callable(progress)):
        raise ValueError(f"progress = {progress!r} is out of range: must be None, True, False or "
                         "callable(done, total)")
    return progress


class Progress:
    """Progress of ``total`` tasks: a tqdm bar (on stderr unless ``stream`` is given), a callable, or nothing.

    Parameters
    ----------
    total : int
        Number of tasks.
    progress : bool, None or callable
        ``None``: draw the bar if a person watches ``stream`` (a terminal or a notebook, :func:`person_watches`);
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
        check_progress(progress)
        self.total = total
        self.done = 0
        self.failed = 0
        self._callback = None if progress is None or isinstance(progress, bool) else progress
        bar = progress is True or (progress is None and person_watches(stream))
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


class PartialInterrupt(KeyboardInterrupt):
    """The ``KeyboardInterrupt`` of an entry point whose answer needs every part of its work (a design search, the
    paper's report): it re-raises the interrupt instead of returning, carrying in ``partial`` what was computed."""

    def __init__(self, message: str, partial: Any) -> None:
        super().__init__(message)
        self.partial = partial


class Cancel(Protocol):
    """What ``simulate(cancel=...)`` polls: anything with ``is_set()``, such as a ``threading.Event``."""

    def is_set(self) -> bool: ...


class CancelToken:
    """A fan-out's cancellation: set by the fan-out when it is interrupted, and set too whenever one of its
    ``parents`` is (the token of the fan-out it runs inside, a caller's ``cancel``), so that a stop asked at any
    level reaches every run below it."""

    def __init__(self, *parents: Cancel | None) -> None:
        self._event = threading.Event()
        self._parents = tuple(p for p in parents if p is not None)

    def set(self) -> None:
        """Ask every run under this token to stop."""
        self._event.set()

    def is_set(self) -> bool:
        """This token or one of its parents was set."""
        return self._event.is_set() or any(p.is_set() for p in self._parents)


#: The token of the fan-out whose task the current thread runs (None outside every fan-out): what
#: ``simulate`` polls besides its own ``cancel``, so a run nested at any depth stops when any level is stopped.
_ACTIVE: ContextVar[CancelToken | None] = ContextVar("vibrodrill_cancel", default=None)


def watched(cancel: Cancel | None) -> Cancel | None:
    """What a run polls: ``cancel`` and the token of the fan-out it runs in (either one set stops it)."""
    active = _ACTIVE.get()
    if active is None or cancel is active:
        return cancel
    return active if cancel is None else CancelToken(cancel, active)


def _in_scope(token: CancelToken, fn: Callable[[T], R], item: T) -> R:
    """``fn(item)`` with ``token`` active in this thread (a worker thread starts with an empty context)."""
    reset = _ACTIVE.set(token)
    try:
        return fn(item)
    finally:
        _ACTIVE.reset(reset)


def in_process(executor: Executor | None) -> bool:
    """Tasks run in this process's threads (the default pool, a ``ThreadPoolExecutor``), where a token reaches."""
    return executor is None or isinstance(executor, ThreadPoolExecutor)


@dataclass(frozen=True)
class Mapped(Generic[R]):
    """What :func:`parallel_map` returns.

    Attributes
    ----------
    results : list
        One entry per item, in item order; ``None`` where the map was interrupted before the item finished.
    interrupted : bool
        A ``KeyboardInterrupt`` (Ctrl-C), or the token of an enclosing fan-out, stopped the map.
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
        A further stop request the map obeys, as it obeys the token of an enclosing fan-out; the map sets it too
        when it is interrupted (for a caller that also hands it to its runs).

    Returns
    -------
    Mapped

    Notes
    -----
    Each task in this process (the calling thread, the map's own pool, a ``ThreadPoolExecutor``) runs under the
    map's :class:`CancelToken`, which every ``simulate`` inside it polls (:func:`watched`), at any depth of
    nesting: a map inside a task gets a token under this one. A ``KeyboardInterrupt`` (Ctrl-C, or raised by a
    task: an interrupted run), or the token of an enclosing fan-out or ``cancel`` being set, stops the map: it
    sets its token, cancels the pending tasks, waits up to ``CANCEL_GRACE`` seconds for the running ones (runs
    stop within about 10 ms of the token), keeps what finished, joins its own pool, and returns with
    ``Mapped.interrupted`` True (the interrupt is not re-raised). A task that ignores the token (a user callable
    that does not return, or a task in another process, which no token reaches) is left to finish in the
    background and its result is dropped; a ``RuntimeWarning`` then says how many, since interpreter exit waits
    for the map's threads. Any other exception from a task stops the map the same way and propagates.
    """
    n_workers = check_workers(executor, workers)
    bar = progress if isinstance(progress, Progress) else Progress(len(items), progress, desc, unit)
    own_pool: ThreadPoolExecutor | None = None
    if executor is None and n_workers > 1 and len(items) > 1:
        own_pool = ThreadPoolExecutor(max_workers=min(n_workers, len(items)), thread_name_prefix="vibrodrill")
    pool: Executor | None = executor if executor is not None else own_pool
    run = _Map(fn, items, bar, failed, CancelToken(cancel, _ACTIVE.get()), cancel)
    interrupted = False
    try:
        if pool is None:
            run.serially()
        else:
            run.fan_out(pool)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        run.release(own_pool)
        if not isinstance(progress, Progress):
            bar.close()
    return Mapped(
        results=run.results,
        interrupted=interrupted,
        executor="serial" if pool is None else type(pool).__name__,
        workers=None if executor is not None else (1 if pool is None else min(n_workers, len(items))),
    )


class _Map(Generic[T, R]):
    """The steps of one :func:`parallel_map`: run the tasks (serially or fanned out), stop them, release the pool."""

    def __init__(self, fn: Callable[[T], R], items: Sequence[T], bar: Progress, failed: Callable[[R], bool] | None,
                 token: CancelToken, cancel: threading.Event | None) -> None:
        self.fn, self.items, self.bar, self.failed, self.token, self.cancel = fn, items, bar, failed, token, cancel
        self.results: list[R | None] = [None] * len(items)
        self.running = 0  # tasks still running after the stop

    def store(self, i: int, r: R) -> None:
        self.results[i] = r
        self.bar.step(failed=bool(self.failed is not None and self.failed(r)))

    def serially(self) -> None:
        """Every task in the calling thread, under the token; a ``KeyboardInterrupt`` once it is set."""
        reset = _ACTIVE.set(self.token)
        try:
            for i, item in enumerate(self.items):
                if self.token.is_set():
                    raise KeyboardInterrupt  # an enclosing fan-out (or the caller's cancel) asked to stop
                self.store(i, self.fn(item))
        except BaseException:
            self.set()
            raise
        finally:
            _ACTIVE.reset(reset)

    def set(self) -> None:
        """Stop every run under the map: its token, and the caller's ``cancel``."""
        self.token.set()
        if self.cancel is not None:
            self.cancel.set()

    def fan_out(self, pool: Executor) -> None:
        """Submit every task to ``pool`` and store each result as it lands; on an interrupt (or the token set
        from above) or a task's exception, :meth:`stop` the rest and re-raise."""
        task = functools.partial(_in_scope, self.token, self.fn) if in_process(pool) else self.fn
        pending: dict[Future[R], int] = {}
        try:
            for i, item in enumerate(self.items):
                pending[pool.submit(task, item)] = i
            while pending:
                finished, _ = wait(pending, timeout=_POLL, return_when=FIRST_COMPLETED)
                for f in finished:
                    self.store(pending.pop(f), f.result())
                if self.token.is_set():
                    raise KeyboardInterrupt  # an enclosing fan-out (or the caller's cancel) asked to stop
                self.bar.update(self.bar.done, self.bar.failed)  # redraws the rate and the time left
        except BaseException:
            self.stop(pending)
            raise

    def stop(self, pending: dict[Future[R], int]) -> None:
        """Set the token, cancel the tasks not started, wait up to ``CANCEL_GRACE`` for the running ones (their
        runs poll the token) and keep those that finished meanwhile."""
        self.set()
        for f in pending:
            f.cancel()
        wait([f for f in pending if not f.done()], timeout=CANCEL_GRACE)
        for f, i in pending.items():
            if f.done() and not f.cancelled() and f.exception() is None:
                self.store(i, f.result())
        self.running = sum(1 for f in pending if not f.done())

    def release(self, own_pool: ThreadPoolExecutor | None) -> None:
        """Shut the map's own pool down: joined when no task is left running (nothing outlives the call), else
        left to finish, with a warning (interpreter exit waits for those threads)."""
        if own_pool is None:
            return
        if self.running:
            warnings.warn(f"{self.running} tasks did not stop within {CANCEL_GRACE:g} s of the interrupt: they "
                          "finish in the background (their results are dropped; interpreter exit waits for them)",
                          RuntimeWarning, stacklevel=4)
        own_pool.shutdown(wait=not self.running, cancel_futures=True)
