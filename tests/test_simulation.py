"""Closed loops on the paper's scenarios meet error bounds; divergence ends cleanly."""
import numpy as np
import pytest

from fwmav.simulation import simulate

T_FROM = 1.0
ATT = ("e_roll", "e_pitch", "e_yaw")
POS = ("e_x", "e_y", "e_z")


def max_error(result, names, t_from):
    window = result.t >= t_from
    return max(np.abs(result[n][window]).max() for n in names)


@pytest.fixture(scope="module")
def hummingbird():
    """The four scenarios on the default vehicle for 3.5 s.

    Transients decay within 0.1 s; the window t ≥ 1 s holds the peaks of D = 10 sin t (π/2) and
    of Ḋ (π), so the analytic steady-state bounds below are attained in it.
    """
    return {name: simulate(name, "hummingbird-robot", duration=3.5)
            for name in ("paper-pd", "paper-model-based", "paper-nn-full-state",
                         "paper-nn-output-feedback")}


def test_all_paper_scenarios_run_to_the_end_on_the_default_vehicle(hummingbird):
    for name, r in hummingbird.items():
        assert r.succeeded, (name, r.message)
        assert np.all(np.isfinite(r["e_roll"]))


def test_pd_attitude_error_is_disturbance_over_stiffness(hummingbird):
    # Steady state of (81) under (80): e ≈ −D/K_p, |D| ≤ 10 N·m, K_p = 30000.
    err = max_error(hummingbird["paper-pd"], ATT, T_FROM)
    assert 0.8 * 10 / 30000 < err < 1.2 * 10 / 30000


def test_model_based_attitude_error_is_set_by_the_observer_lag(hummingbird):
    # D̃ ≈ −M_r K⁻¹ Ḋ (15) ⇒ e_r2 ≈ D̃/K_2, e_r1 ≈ e_r2/K_1: about 1e-11 rad.
    err = max_error(hummingbird["paper-model-based"], ATT, T_FROM)
    assert 1e-12 < err < 5e-11


@pytest.mark.parametrize("name", ["paper-nn-full-state", "paper-nn-output-feedback"])
def test_nn_controllers_converge_far_below_pd(hummingbird, name):
    # Same observer-lag bound as the model-based loop; the network adds little on this vehicle.
    err = max_error(hummingbird[name], ATT, T_FROM)
    assert 1e-12 < err < 5e-11
    assert err < 1e-6 * max_error(hummingbird["paper-pd"], ATT, T_FROM)


def test_output_feedback_is_slightly_worse_than_full_state_feedback(hummingbird):
    # The paper's conclusion (Sec. V.D); both solved at rtol 1e-9, where the solver's part of
    # the error is about 1 % (docs/paper-notes.md, "Engine").
    full = max_error(hummingbird["paper-nn-full-state"], ATT, T_FROM)
    output = max_error(hummingbird["paper-nn-output-feedback"], ATT, T_FROM)
    assert full < output < 3 * full


@pytest.mark.parametrize("name", ["paper-pd", "paper-model-based", "paper-nn-full-state",
                                  "paper-nn-output-feedback"])
def test_position_error_is_set_by_the_position_observer_lag(hummingbird, name):
    # D̃_t ≈ −m K_d⁻¹ Ḋ_t, e_t2 ≈ D̃_t/K_4, e_t1 ≈ e_t2/K_3 (70), (73).
    r = hummingbird[name]
    from fwmav.scenarios.model import load_scenario
    g = load_scenario(name).position_gains
    m = 12.4481e-3
    bound = 10 * m / g["observer_gain"][0, 0] / g["K4"][0, 0] / g["K3"][0, 0]
    err = max_error(r, POS, T_FROM)
    assert 0.5 * bound < err < 2.0 * bound


def test_observers_estimate_the_disturbance(hummingbird):
    r = hummingbird["paper-model-based"]
    window = r.t >= T_FROM
    for axis in ("roll", "pitch", "yaw", "x", "y", "z"):
        d, d_hat = r[f"d_{axis}"][window], r[f"d_hat_{axis}"][window]
        assert np.abs(d_hat - d).max() < 0.01 * np.abs(d).max()


def test_pd_on_unit_vehicle_diverges_with_a_clear_status_not_a_hang():
    r = simulate("paper-pd", "unit", duration=5.0)
    assert not r.succeeded
    assert r.t_stop < 2.0
    assert r.message.startswith("diverged at t =")
    assert np.all(np.isnan(r["roll"][r.t > r.t_stop + 0.01]))


def test_engine_matches_a_tight_tolerance_solve():
    """Default tolerance against rtol = 1e-11 on the well-conditioned unit vehicle."""
    loose = simulate("paper-model-based", "unit", duration=2.0)
    tight = simulate("paper-model-based", "unit", duration=2.0, rtol=1e-11)
    for name in ATT + POS:
        scale = np.abs(tight[name]).max()
        assert np.abs(loose[name] - tight[name]).max() < 1e-5 * scale


def test_engine_matches_independent_scipy_radau_solve():
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from reference_numpy import Reference
    from fwmav.scenarios.model import load_scenario
    from fwmav.vehicle.model import load_vehicle
    from dataclasses import replace
    sc = replace(load_scenario("paper-model-based"), duration=1.0)
    ref = Reference(sc, load_vehicle("unit")).solve(rtol=1e-10)
    ours = simulate(sc, "unit", rtol=1e-10)
    np.testing.assert_allclose(ours["roll"], ref.y[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(ours["x"], ref.y[6], rtol=0, atol=1e-9)


def test_engine_and_scipy_radau_agree_on_the_tiny_attitude_errors_of_the_robot():
    """fwmav and the NumPy reference (SciPy Radau, no shared code) give the same 5e-12 rad
    attitude errors of paper-model-based on the hummingbird robot, to 1 % (measured: 0.3 %)."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from reference_numpy import Reference
    from fwmav.scenarios.model import load_scenario
    from fwmav.vehicle.model import load_vehicle
    from dataclasses import replace
    sc = replace(load_scenario("paper-model-based"), duration=0.5)
    vehicle = load_vehicle("hummingbird-robot")
    reference = Reference(sc, vehicle)
    sol = reference.solve(rtol=1e-9)
    assert sol.success
    ours = simulate(sc, vehicle, rtol=1e-10)
    assert np.array_equal(sol.t, ours.t)
    q_ref = np.array([reference.ref(t)[0][:3] for t in sol.t]).T
    window = ours.t >= 0.2
    for j, name in enumerate(ATT):
        e = ours[name][window]
        other = (sol.y[j] - q_ref[j])[window]
        assert np.abs(e).max() > 1e-12
        assert np.abs(other - e).max() < 0.01 * np.abs(e).max()


def test_recorded_references_are_the_sinusoids_78_79_at_the_samples():
    from fwmav.references import sinusoid
    r = simulate("paper-pd", duration=0.3)
    from fwmav.scenarios.model import load_scenario
    table = load_scenario("paper-pd").reference
    for i in (0, 7, 30):
        expected = sinusoid(r.t[i], table)[0]
        got = [r[f"{a}_ref"][i] for a in ("roll", "pitch", "yaw", "x", "y", "z")]
        np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("arguments, message", [
    (dict(duration=-1.0), "shorter than the output step"),
    (dict(duration=0.001), "shorter than the output step"),
    (dict(duration=float("nan")), "finite"),
    (dict(duration=float("inf")), "finite"),
    (dict(duration="1"), "must be a number"),
    (dict(duration=True), "must be a number"),
    (dict(rtol=0.0), "rtol must be in"),
    (dict(rtol=1.0), "rtol must be in"),
    (dict(rtol=1e-30), "rtol must be in"),
    (dict(rtol=float("nan")), "finite"),
    (dict(rtol="tight"), "must be a number"),
    (dict(callback=5), "callback must be callable"),
    (dict(scenario=5), "scenario must be a name"),
    (dict(vehicle=3.0), "vehicle must be a name"),
    (dict(duration=1e9), "--duration"),
    (dict(duration=10 ** 400), "too large for a float"),
    (dict(rtol=10 ** 400), "too large for a float"),
    (dict(duration=0.015), "not a whole number of output steps .* end at 0.02 s"),
])
def test_bad_arguments_raise_config_error(arguments, message):
    from fwmav.errors import ConfigError
    arguments = {"scenario": "paper-pd", "vehicle": "unit", **arguments}
    with pytest.raises(ConfigError, match=message):
        simulate(arguments.pop("scenario"), arguments.pop("vehicle"), **arguments)


def test_what_a_run_allocates_is_bounded_before_it_starts(monkeypatch):
    from fwmav import simulation
    from fwmav.errors import ConfigError
    from fwmav.scenarios.model import load_scenario
    from fwmav.vehicle.model import load_vehicle
    unit = load_vehicle("unit")

    def need(name):
        scenario = load_scenario(name)
        return simulation.run_bytes(scenario, simulation.state_count(scenario, unit))
    paper, sampled = need("paper-nn-output-feedback"), need("realistic-nn-output-feedback")
    assert 1e6 < paper < sampled < 100e6                        # 20 s runs: megabytes
    monkeypatch.setattr(simulation, "MAX_RUN_BYTES", 1e4)
    monkeypatch.setattr(simulation, "build_run", None)         # never reached
    with pytest.raises(ConfigError, match="shorter duration .* larger output step"):
        simulate("paper-pd", "unit", duration=1.0)


@pytest.mark.parametrize("scenario, overrides", [
    ("paper-nn-full-state", {"attitude.network.nodes": 100000}),          # the Jacobian
    ("paper-model-based", {"disturbance.attitude.gust.std": 1.0,
                           "disturbance.attitude.gust.components": 10 ** 12}),
    ("realistic-pd", {"sensors.delay": 1e6}),                             # the delay's states
])
def test_what_does_not_grow_with_the_horizon_is_bounded_too(scenario, overrides, monkeypatch):
    from fwmav import simulation
    from fwmav.errors import ConfigError
    from fwmav.scenarios.model import load_scenario
    monkeypatch.setattr(simulation, "build_run", None)         # never reached
    with pytest.raises(ConfigError, match="GiB.*network nodes or fewer gust components"):
        simulate(load_scenario(scenario, overrides), "unit", duration=0.1)


def test_a_vehicle_that_leaves_its_reference_beyond_the_limit_is_stopped_as_lost():
    from fwmav.scenarios.model import load_scenario
    from fwmav.status import Outcome
    # the flapping hover without the wingbeat mean in its sensors drifts away (0.19 m in 10 s)
    lost = load_scenario("flapping-hover", {"sensors.average": False,
                                            "scenario.position_error_limit": 0.1})
    result = simulate(lost)
    assert result.status == Outcome.POSITION_ERROR_LIMIT and not result.succeeded
    assert "position_error_limit" in result.message and result.t_stop < 10.0
    settled = simulate("paper-model-based", "unit", duration=1.0)       # no limit: inf
    held = simulate(load_scenario("paper-model-based",
                                  {"scenario.position_error_limit": 0.05}), "unit", duration=1.0)
    assert held.succeeded and np.array_equal(held["e_x"], settled["e_x"])
