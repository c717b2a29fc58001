"""A run that loses its vehicle fails with the outcome that says so; its largest errors and a
stroke held beyond its limit are stated."""
import math

import numpy as np
import pytest

from fwmav import simulate
from fwmav.analysis.lost import attitude_lost, largest_errors, stroke_warning
from fwmav.scenarios.model import load_scenario, shipped_scenarios
from fwmav.status import Outcome


def _signals(n, **values):
    names = ("e_roll", "e_pitch", "e_yaw", "e_x", "e_y", "e_z")
    return {name: np.asarray(values.get(name, np.zeros(n)), dtype=float) for name in names}


def test_largest_errors_are_the_largest_norms_over_the_samples_ignoring_nan():
    sig = _signals(3, e_roll=[0.0, 3.0, np.nan], e_yaw=[0.0, 4.0, np.nan], e_z=[1.0, 0, 2.0])
    assert largest_errors(sig) == (5.0, 2.0)


def test_attitude_lost_reports_the_first_sample_beyond_the_limit_and_none_within_it():
    sig = _signals(4, e_pitch=[0.0, 0.2, 0.6, 0.7])
    assert attitude_lost(np.arange(4.0), sig, 0.5) == (2.0, pytest.approx(0.6))
    assert attitude_lost(np.arange(4.0), sig, 0.8) is None
    assert attitude_lost(np.arange(4.0), sig, math.inf) is None


class _Wings:
    stroke_limit = math.radians(90.0)
    wingbeat_frequency = 10.0


def test_a_stroke_beyond_its_limit_for_more_than_two_wingbeats_is_warned_of():
    t = np.arange(0.0, 1.0, 0.01)
    beyond = np.where(t < 0.3, math.radians(120.0), 0.0)       # 3 wingbeats beyond
    sig = {"stroke_left": beyond, "stroke_right": np.zeros_like(t)}
    assert "left wing's stroke was at or beyond its 90.0 deg limit" in stroke_warning(t, sig,
                                                                                  _Wings)
    held = np.where(t < 0.3, math.radians(90.0), 0.0)        # clipped at the limit
    assert stroke_warning(t, {**sig, "stroke_left": held}, _Wings) is not None
    sig["stroke_left"] = np.where(t < 0.1, math.radians(120.0), 0.0)   # one wingbeat
    assert stroke_warning(t, sig, _Wings) is None
    assert stroke_warning(t, sig, None) is None


def test_the_motor_wings_stroke_is_judged_by_its_peak_not_by_its_phase_at_the_samples():
    t = np.arange(0.0, 1.0, 0.1)            # once a wingbeat (10 Hz), at the mid-stroke
    omega = 2 * math.pi * _Wings.wingbeat_frequency
    amplitude = math.radians(120.0)
    wings = {f"plant.wings[{i}]": np.zeros_like(t) for i in range(8)}
    wings["plant.wings[1]"] = np.full_like(t, amplitude * omega)     # φ = 0, φ̇ at its peak
    sig = {"stroke_left": np.zeros_like(t), "stroke_right": np.zeros_like(t), **wings}
    assert "reaching 120 deg" in stroke_warning(t, sig, _Wings)


def test_every_shipped_scenario_declares_when_it_has_lost_its_vehicle():
    for name in shipped_scenarios():
        s = load_scenario(name)
        assert 0 < s.position_error_limit < math.inf, name
        assert 0 < s.attitude_error_limit < math.inf, name


def test_a_run_beyond_its_attitude_error_limit_fails_as_attitude_error_limit():
    r = simulate(load_scenario("paper-model-based", {"scenario.attitude_error_limit": 0.012}),
                 duration=0.5)
    assert r.status == Outcome.ATTITUDE_ERROR_LIMIT and not r.succeeded
    assert r.message.startswith("lost at t = 0 s: the attitude error reached 0.0173 rad")
    r = simulate(load_scenario("paper-model-based", {"scenario.attitude_error_limit": 0.02}),
                 duration=0.5)
    assert r.succeeded


def test_a_run_beyond_its_position_error_limit_is_lost():
    r = simulate(load_scenario("paper-model-based", {"scenario.position_error_limit": 0.012}),
                 duration=0.5)
    assert r.status == Outcome.POSITION_ERROR_LIMIT
    assert r.message.startswith("lost at t = 0 s: the position left its reference")


def test_the_summary_line_of_a_run_states_its_largest_errors(tmp_path, capsys):
    from fwmav.cli import main
    assert main(["simulate", "paper-model-based", "--duration", "1", "--out",
                 str(tmp_path)]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert "ok, largest errors 0.0173 rad, 0.0173 m, in [0.5, 1] s " in line
