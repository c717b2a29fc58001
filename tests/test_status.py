"""One vocabulary of outcomes: the compiled codes of the engine and guards equal fwmav.status."""
import pytest

from fwmav.closed_loop import dynamics
from fwmav.engine import common
from fwmav.status import GUARD_BASE, Outcome, describe, outcome
from fwmav.sweep import runner


def test_engine_codes_are_the_outcomes():
    assert common.SUCCESS == Outcome.OK
    assert common.NON_FINITE == Outcome.NON_FINITE
    assert common.STEP_TOO_SMALL == Outcome.STEP_TOO_SMALL
    assert common.TOO_MANY_STEPS == Outcome.TOO_MANY_STEPS
    assert common.SINGULAR == Outcome.SINGULAR
    assert common.GUARD_BASE == GUARD_BASE


def test_guard_reasons_are_the_outcomes():
    assert GUARD_BASE + dynamics.PITCH_SINGULAR == Outcome.PITCH_LIMIT
    assert GUARD_BASE + dynamics.BLOW_UP == Outcome.STATE_LIMIT
    assert GUARD_BASE + dynamics.CONTROLLER_DIVERGED == Outcome.CONTROLLER_DIVERGED
    assert GUARD_BASE + dynamics.LAW_FAILED == Outcome.COMPONENT_ERROR
    assert GUARD_BASE + dynamics.LOST == Outcome.POSITION_ERROR_LIMIT


def test_sweep_codes_are_the_outcomes():
    assert runner.INVALID == Outcome.INVALID_INPUT and runner.CRASHED == Outcome.CRASHED


def test_every_outcome_has_a_distinct_label_and_a_message():
    labels = [o.label for o in Outcome]
    assert len(set(labels)) == len(labels)
    assert all(o.message and "code" not in o.message for o in Outcome)


def test_the_guard_message_names_the_reason_not_a_code():
    assert "non-finite" in describe(GUARD_BASE + dynamics.CONTROLLER_DIVERGED)
    assert "reason code" not in describe(Outcome.PITCH_LIMIT)


def test_an_unknown_code_is_refused_by_outcome_and_described_as_unknown():
    with pytest.raises(ValueError, match="not an outcome code"):
        outcome(55)
    assert describe(55) == "unknown status 55"
