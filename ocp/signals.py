"""What SIGINT and SIGTERM do at each stage of a run (main thread only; elsewhere nothing).

- :class:`raising`: the signal raises :class:`ocp.errors.Interrupted` (a KeyboardInterrupt)
  so the step unwinds and cleans up: building the NLP, compiling C (the compiler's process
  group is killed), the staged results of an unfinished run removed. The CLI exits 130/143.
  Once Ipopt has started, the command's outermost raising() only records the signal, so the
  iterate, its checks and its files are never lost to it.
- :class:`stopping`: the signal only sets ``target.stop_requested``; Ipopt's iteration
  callback then stops at its next iteration, and the last iterate is kept and saved.
Each restores the handlers it found.
"""
from __future__ import annotations

import signal
import threading

from .errors import Interrupted

SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


class _Handlers:
    """Install ``handler`` for SIGNALS on entry, restore the previous ones on exit."""

    def handler(self, signum, frame):   # pragma: no cover - overridden
        raise NotImplementedError

    def __enter__(self):
        self.previous = {}
        if _main_thread():
            for sig in SIGNALS:
                self.previous[sig] = signal.signal(sig, self.handler)
        return self

    def __exit__(self, *exc):
        for sig, h in self.previous.items():
            signal.signal(sig, signal.SIG_DFL if h is None else h)
        return False


_outermost: list = []   # the raising() of the whole command, held once Ipopt has started


class raising(_Handlers):
    """SIGINT / SIGTERM raise Interrupted("SIGINT" / "SIGTERM"). Once Ipopt has started (a
    :class:`stopping` block entered) the run has an iterate worth keeping: from then on the
    outermost raising() only records the signal in ``pending`` (the caller finishes writing
    and then exits 130/143)."""

    def __init__(self):
        self.pending, self.held = None, False

    def __enter__(self):
        if not _outermost:
            _outermost.append(self)
        return super().__enter__()

    def __exit__(self, *exc):
        if _outermost and _outermost[0] is self:
            _outermost.clear()
        return super().__exit__(*exc)

    def handler(self, signum, frame):
        name = signal.Signals(signum).name
        if self.held:
            self.pending = name
            return
        raise Interrupted(name)


class stopping(_Handlers):
    """SIGINT / SIGTERM set ``target.stop_requested`` to the signal's name."""

    def __init__(self, target):
        self.target = target

    def __enter__(self):
        for r in _outermost:
            r.held = True
        return super().__enter__()

    def handler(self, signum, frame):
        self.target.stop_requested = signal.Signals(signum).name
