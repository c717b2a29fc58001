"""Ctrl-C that ends a run cleanly, whatever it is doing: compiling, integrating, writing.

Python handles SIGINT between bytecodes of whatever Python code runs next, and raises
``KeyboardInterrupt`` there. Some places cannot pass that exception on:

- Python called back from numba's compiled code (``_numba_unpickle``, which rebuilds a
  constant or an exception): the exception cannot cross the compiled frames and comes
  out as ``SystemError: ... returned a result with an exception set``;
- llvmlite, while numba compiles: LLVM calls back into it (``_raw_object_cache_notify``,
  a ctypes callback; ctypes prints "Exception ignored" and numba then fails with
  ``RuntimeError: no compiled object yet``), and an object interrupted while it is
  built fails again when it is finalised;
- a finaliser (``__del__``) or a weak reference's callback: Python prints "Exception
  ignored" and the run goes on;
- code that ``eval``/``exec`` run from a string: CPython then ends the process by SIGINT
  at exit, with status -2 instead of the command's 130.

:func:`handled` (the command line runs every command in it) raises the interrupt at once,
except in such a place: there it asks again :data:`RETRY` later. Python also drops an
exception raised in a weakref callback or a finaliser that no name reveals; so a signal
is asked again :data:`GRACE` after it raised, and raised again if the command still runs
and is not handling it (cleaning up in ``finally`` or ``except``).
:func:`compiled_code` goes further around calls of compiled code, which may call back at
any time: the interrupt is recorded and raised when the call has returned (an
integration chunk, a fraction of a second), or at once if numba is still compiling the
function. :func:`uninterrupted` holds it back over a few calls that belong together.

Compiled code that never returns (a user's law stuck in a loop) never lets Python run the
handler. So a whole command (``handled(final=True)``) asks the system to restore SIGINT's
default action once a first SIGINT has been delivered (``SA_RESETHAND``, on Linux): the
first Ctrl-C ends the command cleanly where it can, and a second ends the process at once,
by the signal (a shell reports status 130), whatever it runs. Every file a command writes
is renamed into place whole (:mod:`fwmav.output`), so nothing partial is left.
"""
import ctypes
import ctypes.util
import _thread
import os
import signal
import sys
import threading
from contextlib import contextmanager

#: Python functions that C code calls and that must not raise (see the module notes);
#: an exception raised in a finaliser (``__del__``) is lost.
_CALLBACKS = ("_numba_unpickle", "__del__")
#: Callbacks of weak references (``WeakKeyDictionary``, ``WeakSet``) run from C, where an
#: exception is printed and lost like a finaliser's.
_WEAKREF = (f"{os.sep}weakref.py", f"{os.sep}_weakrefset.py")
#: llvmlite wraps LLVM's objects and calls (and LLVM calls back into it): an exception
#: in the middle of one leaves a half-built object whose finaliser fails.
_LLVMLITE = f"{os.sep}llvmlite{os.sep}"
#: The file name of code that eval() or exec() runs from a string (namedtuple, dataclass,
#: numpy): a KeyboardInterrupt leaving it makes CPython 3.11 end the process by SIGINT at
#: exit (status -2), whatever the command returned.
_EVAL = "<string>"
#: numba's Python-level entry to compilation: frames below it are compiler code.
_COMPILER_FRAMES = ("_compile_for_args", "compile")
RETRY = 0.02     # s: ask again this soon after a signal that arrived where it cannot raise
GRACE = 1.0      # s: ... and this long after one raised, in case the exception was lost


def _in(frame, names, module):
    """True if ``frame`` or a frame that called it runs a function of ``names`` (any if
    None) in a file whose path contains ``module``."""
    while frame is not None:
        code = frame.f_code
        if (names is None or code.co_name in names) and module in code.co_filename:
            return True
        frame = frame.f_back
    return False


def _in_eval(frame):
    """True inside code run by eval() or exec() of a string (not ``python -c`` itself)."""
    while frame is not None:
        code = frame.f_code
        if code.co_filename == _EVAL and code.co_name == "<module>" and frame.f_back:
            return True
        frame = frame.f_back
    return False


def _in_callback(frame):
    """True inside a callback from C, a finaliser, llvmlite, or code run by eval/exec."""
    return (_in(frame, _CALLBACKS, "") or _in(frame, None, _LLVMLITE) or _in_eval(frame)
            or any(_in(frame, None, module) for module in _WEAKREF))


def _compiling(frame):
    return _in(frame, _COMPILER_FRAMES, "numba")


def _flush():
    """A Python call: the interpreter handles a pending signal on entering it."""


class _Handler:
    """The SIGINT handler while a block of fwmav runs: raise where safe, hold where asked."""

    def __init__(self, previous):
        self.previous = previous
        self.holds = []          # "compiled" or "all", innermost last
        self.pending = False
        self.done = False
        self.asked = False       # the next call is our own retry
        self.lock = threading.Lock()
        self.timer = None

    def __call__(self, signum, frame):
        if self.done:
            return
        retry, self.asked = self.asked, False
        if retry and isinstance(sys.exc_info()[1], KeyboardInterrupt):
            self._ask_again(GRACE)               # not lost: still being handled (cleanup)
            return
        hold = self.holds[-1] if self.holds else None
        if hold == "all" or (hold == "compiled" and not _compiling(frame)):
            self.pending = True
        elif _in_callback(frame):
            self._ask_again(RETRY)
        elif self.previous is not signal.default_int_handler:
            self.previous(signum, frame)         # a handler of the program that called us
        else:
            self._ask_again(GRACE)
            raise KeyboardInterrupt

    def _ask_again(self, delay):
        with self.lock:
            if self.timer is not None:
                self.timer.cancel()
            self.timer = threading.Timer(delay, self._trip)
            self.timer.daemon = True
            self.timer.start()

    def _trip(self):
        with self.lock:
            if not self.done:
                self.asked = True
                _thread.interrupt_main()

    def close(self, then=None):
        with self.lock:
            self.done = True
            if self.timer is not None:
                self.timer.cancel()
        _flush()                 # a trip already sent is handled (and dropped) here
        signal.signal(signal.SIGINT, self.previous if then is None else then)


#: ``struct sigaction`` of glibc on Linux: the handler (a pointer), the mask (1024 bits),
#: then the flags.
_SA_FLAGS_AT = ctypes.sizeof(ctypes.c_void_p) + 128
_SA_RESETHAND = 0x80000000


def _second_ends_at_once():
    """Have the system restore SIGINT's default action when one is delivered (Linux; a no-op
    elsewhere): the next Ctrl-C then ends the process even inside compiled code. True if
    done."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        action = (ctypes.c_char * 512)()    # larger than any struct sigaction
        if libc.sigaction(signal.SIGINT, None, action) != 0:
            return False
        flags = ctypes.c_int.from_buffer(action, _SA_FLAGS_AT)
        flags.value |= ctypes.c_int(_SA_RESETHAND).value
        return libc.sigaction(signal.SIGINT, action, None) == 0
    except (OSError, AttributeError, ValueError):
        return False


def _installable():
    return (threading.current_thread() is threading.main_thread()
            and callable(signal.getsignal(signal.SIGINT)))


@contextmanager
def handled(final=False):
    """Raise Ctrl-C as ``KeyboardInterrupt`` where it can propagate, and never lose it.

    Does nothing outside the main thread (Python runs signal handlers there only) or
    when SIGINT is not handled by a Python function (ignored, or the default action).
    ``final=True`` (a whole command): a second Ctrl-C ends the process at once, by the
    signal (:func:`_second_ends_at_once`); once the block has ended, SIGINT is ignored, so
    that a late Ctrl-C cannot kill the interpreter by signal while it reports and shuts
    down; the command's outcome is decided by then.
    """
    if not _installable() or isinstance(signal.getsignal(signal.SIGINT), _Handler):
        yield
        return
    handler = _Handler(signal.getsignal(signal.SIGINT))
    signal.signal(signal.SIGINT, handler)
    if final:
        _second_ends_at_once()
    try:
        yield
    finally:
        handler.close(signal.SIG_IGN if final else None)


@contextmanager
def _held(kind):
    if not _installable():
        yield
        return
    with handled():
        handler = signal.getsignal(signal.SIGINT)
        handler.holds.append(kind)
        try:
            yield
        finally:
            handler.holds.pop()
        if handler.pending and not handler.holds:
            handler.pending = False
            handler(signal.SIGINT, sys._getframe())


def compiled_code():
    """Hold SIGINT back while the block runs compiled code; raise it when the block ends.

    Raised at once (where safe) while numba compiles.
    """
    return _held("compiled")


def uninterrupted():
    """Hold SIGINT back until the block ends (a few file-system calls that belong together)."""
    return _held("all")
