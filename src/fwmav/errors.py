"""Exceptions raised for bad input."""


class ConfigError(ValueError):
    """A vehicle or scenario file (or a value in it) is invalid.

    The message names the file and the offending field; the command line prints it
    without a traceback.
    """


class NonFiniteOutput(FloatingPointError):
    """A component's law returned a value that is not finite (raised by the closed loop's
    compiled code, :mod:`fwmav.closed_loop.faults`): ``args = (kind, output)``, e.g.
    ``("attitude", "torque")``."""


class ComponentError(RuntimeError):
    """A component's law raised, or returned what it may not, during a run.

    ``kind``, ``reference``: the component (``"attitude controller"``, its file and class);
    ``time``: when (s); ``exception``: what it
    raised; ``frames``: the user's own frames of its traceback, as text. The run stops with
    the outcome ``component_error`` (:mod:`fwmav.status`).
    """

    def __init__(self, kind, reference, time, exception, frames=""):
        self.kind, self.reference, self.time = kind, reference, time
        self.exception, self.frames = exception, frames
        #: what failed, without the time: "the attitude controller f.py:Law raised ..."
        self.what = f"the {kind} {reference} raised {describe_exception(exception)}"
        super().__init__(f"at t = {time:.6g} s, {self.what}"
                         + (f"\n{frames}" if frames else ""))


def describe_exception(exc):
    """``Type: message`` of an exception (``sys.exit(N)`` for a ``SystemExit``)."""
    if isinstance(exc, SystemExit):
        return f"SystemExit (sys.exit({exc.code!r}))"
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__
