"""Ctrl-C around compiled code: held back while numba's machine code runs, raised after.

numba's compiled functions call back into Python now and then (``_numba_unpickle``,
to rebuild a constant or an exception). A SIGINT that arrives while they run is
handled by Python in that callback; the ``KeyboardInterrupt`` raised there cannot
propagate through the compiled frames and comes out as ``SystemError: ... returned a
result with an exception set``. Inside :func:`compiled_code` the signal is recorded
instead and raised as the usual ``KeyboardInterrupt`` when the block ends, so a
chunk of integration finishes (a fraction of a second) before the run stops.

While numba compiles or loads its cache (plain Python, possibly tens of seconds on
a cold start) the interrupt is raised at once.
"""
import signal
import threading
from contextlib import contextmanager

#: numba's Python-level entry to compilation: frames below it are compiler code.
_COMPILER_FRAMES = ("_compile_for_args", "compile")


def _compiling(frame):
    """True if ``frame`` is inside numba's compiler (or its cache loader)."""
    while frame is not None:
        code = frame.f_code
        if code.co_name in _COMPILER_FRAMES and "numba" in code.co_filename:
            return True
        frame = frame.f_back
    return False


@contextmanager
def _hold(immediate):
    """Record SIGINT while the block runs (raise it at once where ``immediate(frame)``)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if not callable(previous):
        yield
        return
    pending = []

    def hold(signum, frame):
        if immediate(frame):
            raise KeyboardInterrupt
        pending.append((signum, frame))

    signal.signal(signal.SIGINT, hold)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pending:
        previous(*pending[0])


def compiled_code():
    """Hold SIGINT back while the block runs compiled code; raise it when the block ends.

    Raised at once while numba compiles. Does nothing outside the main thread (Python
    runs signal handlers there only) or when SIGINT is not handled by a Python
    function (ignored, or the default action).
    """
    return _hold(_compiling)


def uninterrupted():
    """Hold SIGINT back until the block ends (a few file-system calls that belong together)."""
    return _hold(lambda frame: False)
