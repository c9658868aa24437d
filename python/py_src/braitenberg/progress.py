"""Progress of long jobs (batches, sweeps, the navigation benchmark, tuning).

Every long job of the package takes ``progress=``:

- ``None`` (the default): a bar on stderr when stderr is a terminal, nothing otherwise;
- ``True``: always report (a bar on a terminal, otherwise a line at every tenth of the job);
- ``False``: nothing;
- a callable ``progress(done, total)``: called with the number of finished units each time it
  grows (from the job's own thread; an exception raised there stops the job).

The bar is tqdm's when tqdm is installed, otherwise a plain one.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import IO, Protocol, Union

__all__ = ["Callback", "ProgressArg", "Reporter", "Sink", "reporter"]

#: ``progress(done, total)``.
Callback = Callable[[int, int], None]
#: What a ``progress=`` argument may be.
ProgressArg = Union[bool, Callback, None]


class Sink(Protocol):
    """What a job reports to: called ``(done, total)``, closed at the end."""

    def __call__(self, done: int, total: int) -> None: ...

    def close(self) -> None: ...


class Reporter:
    """A :class:`Sink` that draws progress on ``stream``."""

    def __init__(self, total: int, desc: str, *, stream: IO[str] | None = None) -> None:
        self.total = max(0, int(total))
        self.desc = desc
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.started = time.perf_counter()
        self.done = 0
        self._next_line = 0.0
        self._bar = None
        if self.tty:
            try:
                import tqdm  # type: ignore[import-untyped,import-not-found,unused-ignore]
            except ImportError:
                pass
            else:
                self._bar = tqdm.tqdm(total=self.total, desc=desc, file=self.stream,
                                      unit="run", leave=True, dynamic_ncols=True)
        self._closed = False

    def __call__(self, done: int, total: int) -> None:
        done = max(0, min(int(done), int(total)))
        if self._bar is not None:
            self._bar.update(done - self.done)
            self.done = done
            return
        self.done = done
        elapsed = time.perf_counter() - self.started
        share = done / total if total else 1.0
        if self.tty:
            width = 28
            filled = round(width * share)
            self.stream.write(f"\r{self.desc} [{'#' * filled}{'-' * (width - filled)}] "
                              f"{done}/{total} {elapsed:.1f} s")
            self.stream.flush()
        elif share >= self._next_line or done == total:
            self.stream.write(f"{self.desc}: {done}/{total} ({100 * share:.0f} %) "
                              f"{elapsed:.1f} s\n")
            self.stream.flush()
            self._next_line = min(1.0, share + 0.1)

    def close(self) -> None:
        """Ends the bar (a newline on a terminal)."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif self.tty:
            self.stream.write("\n")
            self.stream.flush()


class _Quiet:
    def __call__(self, done: int, total: int) -> None:
        pass

    def close(self) -> None:
        pass


def reporter(progress: ProgressArg, total: int, desc: str, *,
             stream: IO[str] | None = None) -> Sink:
    """The reporter of a job for a ``progress=`` argument (see the module docs).

    Raises:
        TypeError: ``progress`` is neither a bool, None nor a callable.
    """
    if progress is False:
        return _Quiet()
    if progress is None or progress is True:
        s = sys.stderr if stream is None else stream
        if progress is None and not bool(getattr(s, "isatty", lambda: False)()):
            return _Quiet()
        return Reporter(total, desc, stream=s)
    if callable(progress):
        return _Wrapped(progress)
    raise TypeError(f"progress must be True, False, None or a callable (done, total), got "
                    f"{type(progress).__name__}")


class _Wrapped:
    def __init__(self, fn: Callback) -> None:
        self.fn = fn

    def __call__(self, done: int, total: int) -> None:
        self.fn(done, total)

    def close(self) -> None:
        pass
