"""The realistic-* scenarios run on the hummingbird robot and keep the paper's ordering."""
import numpy as np
import pytest

from fwmav.analysis.stability import check
from fwmav.scenarios.model import REALISTIC_SCENARIOS, load_scenario
from fwmav.simulation import simulate


@pytest.fixture(scope="module")
def results():
    return {name: simulate(load_scenario(name, {"scenario.duration": 4.0}))
            for name in REALISTIC_SCENARIOS}


def attitude_rms(result, t_from=2.0):
    w = result.t >= t_from
    e = np.column_stack([result[f"e_{a}"][w] for a in ("roll", "pitch", "yaw")])
    return float(np.sqrt(np.mean(e ** 2)))


@pytest.mark.parametrize("name", REALISTIC_SCENARIOS)
def test_realistic_scenario_is_sampled_noisy_limited_and_runs(results, name):
    sc = load_scenario(name)
    assert sc.sample_rate == 1000.0 and sc.sensors.active and sc.actuators.has_lag
    assert np.all(np.isfinite(sc.actuators.limit)) and not sc.model_error.products_of_inertia
    r = results[name]
    assert r.succeeded, r.message
    limit = sc.actuators.limit
    applied = np.column_stack([r[f"u_applied_{a}"] for a in ("roll", "pitch", "yaw", "x", "y",
                                                              "z")])
    assert np.all(np.abs(applied) <= limit)


def test_observer_laws_track_attitude_seven_times_better_than_pd_and_four_on_output_feedback(
        results):
    # over [2, 4] s, measured: 8.2 (model-based), 9.2 (NN full state) and 4.9 (NN output
    # feedback) times; over the whole 20 s runs 11.2, 12.4 and 6.3
    pd = attitude_rms(results["realistic-pd"])
    for name in ("realistic-model-based", "realistic-nn-full-state"):
        assert attitude_rms(results[name]) < pd / 7
    assert attitude_rms(results["realistic-nn-output-feedback"]) < pd / 4
    assert attitude_rms(results["realistic-model-based"]) < 0.01


def test_output_feedback_is_worse_than_full_state_feedback(results):
    assert attitude_rms(results["realistic-nn-output-feedback"]) > \
        attitude_rms(results["realistic-nn-full-state"])


def test_paper_conditions_are_reported_violated_for_insect_scale_gains():
    report = check("realistic-model-based", young="paper")   # unit Young weights
    assert {c.equation for c in report.violated} == {"(23)", "(77)"}
