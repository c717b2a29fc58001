"""How a run ended: one vocabulary shared by the engine, the guards, metrics and sweeps.

Every outcome has a code (stored in ``SimulationResult.status`` and in the ``status``
column of a sweep), a name (written in tables: ``ok``, ``pitch_limit``, ...) and a
message. The codes of the integrators and of the closed-loop guards are compiled
constants (:mod:`fwmav.engine.common`, :mod:`fwmav.closed_loop.dynamics`); the
values here equal them, and a test says so.

=================== ====== =============================================================
name                code   meaning
=================== ====== =============================================================
``ok``              0      the run reached its horizon
``non_finite``      1      the state or its derivative became non-finite
``step_too_small``  2      the integrator's step fell below its minimum
``too_many_steps``  3      the integrator's step budget ran out
``singular``        4      the integrator's stage matrix was singular
``pitch_limit``     101    |pitch| reached the scenario's limit (``T(q)`` of (1) is
                           singular at ±90°)
``state_limit``     102    a plant state left the plausible range
``controller_       103    a controller state became non-finite (sampled-data runs)
diverged``
``position_error_   104    the position left its reference (79) by more than the
limit``                    scenario's ``position_error_limit``: the vehicle is lost
``component_error`` 105    a component's law raised an error (the run's message names the
                           component, its exception and where in its file)
``attitude_error_   106    a recorded attitude error exceeded the scenario's
limit``                    ``attitude_error_limit``: the vehicle failed its task
``invalid_input``   -1     the run's inputs were refused (e.g. a sampled gain < 0)
``crashed``         -2     the run raised an unexpected error
``worker_lost``     -3     the process running it died (sweeps)
``window_not_       -4     the metrics window is not covered by the run's samples
covered``                  (metrics only: the run itself may be ``ok``)
``non_finite_       -5     a sample in the metrics window is non-finite (metrics only)
samples``
=================== ====== =============================================================
"""
from enum import IntEnum

#: Offset of the guard codes in the integrators' status (``GUARD_BASE + k``).
GUARD_BASE = 100


class Outcome(IntEnum):
    """The outcome of a run; ``int(outcome)`` is its stored code."""

    OK = 0
    NON_FINITE = 1
    STEP_TOO_SMALL = 2
    TOO_MANY_STEPS = 3
    SINGULAR = 4
    PITCH_LIMIT = GUARD_BASE + 1
    STATE_LIMIT = GUARD_BASE + 2
    CONTROLLER_DIVERGED = GUARD_BASE + 3
    POSITION_ERROR_LIMIT = GUARD_BASE + 4
    COMPONENT_ERROR = GUARD_BASE + 5
    ATTITUDE_ERROR_LIMIT = GUARD_BASE + 6
    INVALID_INPUT = -1
    CRASHED = -2
    WORKER_LOST = -3
    WINDOW_NOT_COVERED = -4
    NON_FINITE_SAMPLES = -5

    @property
    def label(self):
        """The name written in tables, e.g. ``"pitch_limit"``."""
        return self.name.lower()

    @property
    def message(self):
        """What the outcome means, in words."""
        return _MESSAGES[self]


_MESSAGES = {
    Outcome.OK: "ok",
    Outcome.NON_FINITE: "the state or its derivative became non-finite",
    Outcome.STEP_TOO_SMALL: "the integrator's step size fell below its minimum",
    Outcome.TOO_MANY_STEPS: "the integrator's step budget ran out",
    Outcome.SINGULAR: "the integrator's stage matrix I/(gamma h) - J is singular",
    Outcome.PITCH_LIMIT: "|pitch| reached the limit (T(q) is singular at 90 deg)",
    Outcome.STATE_LIMIT: "a plant state exceeded the divergence limit",
    Outcome.CONTROLLER_DIVERGED: "a controller state became non-finite",
    Outcome.POSITION_ERROR_LIMIT: "the position left its reference by more than the "
                                  "scenario's position_error_limit (the vehicle is lost)",
    Outcome.COMPONENT_ERROR: "a component's law raised an error",
    Outcome.ATTITUDE_ERROR_LIMIT: "the attitude left its reference by more than the "
                                  "scenario's attitude_error_limit",
    Outcome.INVALID_INPUT: "the run's inputs were refused",
    Outcome.CRASHED: "the run raised an unexpected error",
    Outcome.WORKER_LOST: "the process running it died",
    Outcome.WINDOW_NOT_COVERED: "the metrics window is not covered by the samples",
    Outcome.NON_FINITE_SAMPLES: "a sample in the metrics window is non-finite",
}


def outcome(code):
    """The :class:`Outcome` of a stored code; ``ValueError`` for a code that is none."""
    try:
        return Outcome(int(code))
    except ValueError:
        raise ValueError(f"{code!r} is not an outcome code; known: "
                         f"{', '.join(f'{o.label}={int(o)}' for o in Outcome)}") from None


def describe(code):
    """The message of a code, or ``"unknown status N"`` for a code that is none."""
    try:
        return outcome(code).message
    except ValueError:
        return f"unknown status {int(code)}"
