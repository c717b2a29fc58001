"""Sampled-data control with zero-order hold, sensors and actuators (fwmav.closed_loop.sampled)."""
import numpy as np
import pytest

from fwmav.references import sinusoid
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import simulate

# PD gains that damp the unit vehicle critically (the paper's PD gains do not), position gains
# a slow sample rate can hold (the paper's K_4/m = 600 1/s cannot at 100 Hz) and disturbances
# these gains reject to a few hundredths of a radian
CALM_PD = {"attitude.Kp": 4.0, "attitude.Kd": 4.0, "position.K3": 4.0, "position.K4": 4.0,
           "disturbance.attitude.amplitude": 0.1, "disturbance.position.amplitude": 0.1,
           "scenario.rtol": 1e-8}


def pd(overrides, duration=2.0):
    return load_scenario("paper-pd", {**CALM_PD, "scenario.duration": duration, **overrides})


def errors(r, t_from=1.0):
    w = r.t >= t_from
    return np.column_stack([r[f"e_{a}"][w] for a in ("roll", "pitch", "yaw", "x", "y", "z")])


def test_faster_sampling_converges_to_the_continuous_loop():
    base = {"scenario.duration": 2.0, "scenario.rtol": 1e-7}
    cont = errors(simulate(load_scenario("paper-model-based", base), "unit"))
    gaps = []
    for rate in (1000.0, 4000.0):
        r = simulate(load_scenario("paper-model-based", {**base, "control.sample_rate": rate}),
                     "unit")
        assert r.status == 0
        gaps.append(np.abs(errors(r) - cont).max())
    assert gaps[1] < gaps[0] / 2          # zero-order hold: the gap shrinks like T


def test_delayed_pd_command_uses_the_state_of_delay_samples_earlier():
    sc = pd({"control.sample_rate": 1000.0, "sensors.delay": 0.01})   # 10 samples = 1 output
    r = simulate(sc, "unit")
    ref = np.array([sinusoid(t, sc.reference) for t in r.t])          # (n, 3, 6)
    q = np.column_stack([r[a] for a in ("roll", "pitch", "yaw")])
    dq = np.column_stack([r[a] for a in ("roll_rate", "pitch_rate", "yaw_rate")])
    u = np.column_stack([r[f"u_{a}"] for a in ("roll", "pitch", "yaw")])
    expected = -4.0 * (q[:-1] - ref[1:, 0, :3]) - 4.0 * (dq[:-1] - ref[1:, 1, :3])   # (81)
    np.testing.assert_allclose(u[1:], expected, rtol=1e-12, atol=1e-15)


def test_sensor_noise_has_its_standard_deviation_and_is_reproducible_from_its_seed():
    noisy = {"control.sample_rate": 100.0, "sensors.attitude_noise": 1e-3, "sensors.seed": 3}
    a = simulate(pd(noisy, 20.0), "unit")
    b = simulate(pd(noisy, 20.0), "unit")
    c = simulate(pd({**noisy, "sensors.seed": 4}, 20.0), "unit")
    np.testing.assert_array_equal(a["u_roll"], b["u_roll"])
    assert not np.array_equal(a["u_roll"], c["u_roll"])
    # PD (81) on the measured angles: u − u(true state) = −K_p · noise
    ref = np.array([sinusoid(t, pd(noisy).reference) for t in a.t])
    clean = -4.0 * (a["roll"] - ref[:, 0, 0]) - 4.0 * (a["roll_rate"] - ref[:, 1, 0])
    noise = (a["u_roll"] - clean) / -4.0
    assert noise.std() == pytest.approx(1e-3, rel=0.1)


def test_output_feedback_ignores_rate_measurements_when_sampled():
    base = {"scenario.duration": 1.0, "scenario.rtol": 1e-6, "control.sample_rate": 1000.0,
            "attitude.high_gain_observer.epsilon": 0.02, "sensors.seed": 5}
    quiet = simulate(load_scenario("paper-nn-output-feedback", base), "unit")
    loud = simulate(load_scenario("paper-nn-output-feedback",
                                  {**base, "sensors.rate_noise": 10.0}), "unit")
    for name in ("u_roll", "u_pitch", "u_yaw", "roll", "d_hat_roll"):
        np.testing.assert_array_equal(quiet[name], loud[name])


def test_saturation_bounds_the_applied_torque_in_both_loop_kinds():
    for extra in ({}, {"control.sample_rate": 1000.0}):
        sc = load_scenario("paper-model-based", {"scenario.duration": 1.0, "scenario.rtol": 1e-6,
                                                 "actuators.torque_limit": 0.5, **extra})
        r = simulate(sc, "unit")
        u_cmd, u = r["u_roll"], r["u_applied_roll"]
        ok = np.isfinite(u)
        assert np.all(np.abs(u[ok]) <= 0.5) and np.abs(u_cmd[ok]).max() > 0.5
        np.testing.assert_array_equal(u[ok], np.clip(u_cmd[ok], -0.5, 0.5))


def test_actuator_lag_follows_the_held_command_exactly():
    tau, rate = 0.05, 100.0
    sc = pd({"control.sample_rate": rate, "actuators.torque_lag": tau}, 1.0)
    r = simulate(sc, "unit")
    u_cmd, u = r["u_roll"], r["u_applied_roll"]
    decay = np.exp(-1.0 / (rate * tau))
    # zero-order hold into τ u̇_a = u_c − u_a: u_a(k+1) = u_c(k) + (u_a(k) − u_c(k)) e^(−T/τ)
    np.testing.assert_allclose(u[1:], u_cmd[:-1] + (u[:-1] - u_cmd[:-1]) * decay,
                               rtol=1e-6, atol=1e-9)
    assert u[0] == u_cmd[0]                  # actuators start at the first command


def test_paper_gains_sampled_on_the_insect_vehicle_diverge_with_a_reason():
    sc = load_scenario("paper-model-based", {"scenario.duration": 1.0, "scenario.rtol": 1e-6,
                                             "control.sample_rate": 1000.0})
    r = simulate(sc, "hummingbird-robot")
    assert r.status != 0 and "diverged" in r.message and r.t_stop < 1.0
    assert np.isnan(r["roll"][-1]) and np.isfinite(r["roll"][0])


def test_dead_zone_removes_small_commands_from_the_applied_input():
    sc = pd({"control.sample_rate": 1000.0, "actuators.force_dead_zone": 0.05}, 1.0)
    r = simulate(sc, "unit")
    u_cmd, u = r["u_x"], r["u_applied_x"]
    expected = np.sign(u_cmd) * np.maximum(np.abs(u_cmd) - 0.05, 0.0)
    np.testing.assert_array_equal(u, expected)
    assert np.any(u == 0.0) and np.any(u != 0.0)


def test_disturbance_step_and_gust_reach_the_plant_in_the_continuous_loop():
    sc = load_scenario("paper-model-based", {
        "scenario.duration": 1.0, "scenario.rtol": 1e-6,
        "disturbance.attitude.step.time": 0.5, "disturbance.attitude.step.size": 2.0,
        "disturbance.position.gust.std": 0.3, "disturbance.position.gust.band": [0.5, 3.0]})
    r = simulate(sc, "unit")
    assert r.status == 0
    jump = r["d_roll"] - 10.0 * np.sin(r.t)
    np.testing.assert_allclose(jump[r.t < 0.5], 0.0, atol=1e-12)
    np.testing.assert_allclose(jump[r.t >= 0.5], 2.0, atol=1e-12)
    gust = r["d_x"] - 10.0 * np.sin(r.t)
    assert 0.05 < gust.std() < 1.0
    # the observer follows the step: D̂ ends within a few percent of D
    assert abs(r["d_hat_roll"][-1] - r["d_roll"][-1]) < 0.05 * abs(r["d_roll"][-1])


def test_taylor_disturbance_between_samples_gives_the_run_of_the_exact_disturbance(monkeypatch):
    """The polynomial of the gusts and sinusoid about each sample changes nothing but cost."""
    import fwmav.simulation as simulation
    sc = load_scenario("realistic-model-based", {"scenario.duration": 2.0})
    taylor = simulate(sc)
    monkeypatch.setattr(simulation, "taylor_span", lambda *args: (1, -1))
    exact = simulate(sc)
    assert taylor.succeeded and exact.succeeded
    for name in ("roll", "yaw", "x", "z", "d_roll", "d_z", "u_pitch", "d_hat_roll"):
        scale = np.abs(exact[name]).max()
        assert scale > 0
        np.testing.assert_allclose(taylor[name], exact[name], rtol=0, atol=1e-13 * scale)
