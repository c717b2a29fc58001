"""The plant and the closed loops as python-control systems: what they evaluate, their
inputs and outputs, their operating points and how python-control is imported."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fwmav.control as fc
from fwmav.closed_loop import dynamics
from fwmav.closed_loop.control import SIG_REF, SIG_U_CMD
from fwmav.errors import ConfigError
from fwmav.references import sinusoid
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.attitude import inertia_matrix
from fwmav.vehicle.model import load_vehicle

ROOT = Path(__file__).resolve().parents[2]
AXES = ("roll", "pitch", "yaw", "x", "y", "z")
POSE = [0, 1, 2, 6, 7, 8]


@pytest.fixture(scope="module")
def pd_unit():
    scenario, vehicle = load_scenario("paper-pd"), load_vehicle("unit")
    return scenario, vehicle, build_run(scenario, vehicle), fc.closed_loop_system(scenario,
                                                                                  vehicle)


def test_closed_loop_system_is_the_compiled_loop_of_the_run_with_its_recorded_signals(pd_unit):
    scenario, vehicle, run, sys = pd_unit
    assert tuple(sys.state_labels) == run.state_names
    assert tuple(sys.output_labels) == tuple(f"e_{a}" for a in AXES) + tuple(
        f"u_{a}" for a in AXES)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.37, 4.2):
        x = run.x0 + rng.normal(scale=0.05, size=run.x0.size)
        dx = np.zeros(x.size)
        run.evaluate(t, x, dx)
        np.testing.assert_array_equal(sys.dynamics(t, x, np.zeros(12)), dx)
        sig = dynamics.signals(run.loop.evaluate(), np.array([t]), x[None, :], run.p)[0]
        np.testing.assert_array_equal(sys.output(t, x, np.zeros(12)),
                                      np.concatenate([x[POSE] - sig[SIG_REF:SIG_REF + 6],
                                                      sig[SIG_U_CMD:SIG_U_CMD + 6]]))


def test_disturbance_inputs_add_to_the_scenario_disturbance_where_it_enters(pd_unit):
    scenario, vehicle, run, _ = pd_unit
    sys = fc.closed_loop_system(scenario, vehicle, outputs=[f"d_{a}" for a in AXES])
    x, t = run.x0 + 0.03, 1.3
    d = np.array([0.4, -0.2, 0.7, 1.5, -2.0, 0.5])
    u = np.concatenate([d, np.zeros(6)])
    scenario_d = dynamics.disturbance_at(t, run.p)
    np.testing.assert_allclose(sys.output(t, x, u), scenario_d + d, rtol=1e-14)
    change = sys.dynamics(t, x, u) - sys.dynamics(t, x, np.zeros(12))
    # the torques through M_r(q)⁻¹ (3), the inertial forces through M_t⁻¹ (61); the
    # controllers do not see the disturbance
    np.testing.assert_allclose(change[3:6], np.linalg.solve(
        inertia_matrix(vehicle.inertia, x[0:3]), d[:3]), rtol=1e-12)
    np.testing.assert_allclose(change[9:12], d[3:] / vehicle.mass, rtol=1e-12)
    assert np.all(change[:3] == 0.0) and np.all(change[12:] == 0.0)


def test_reference_inputs_shift_the_tracked_reference(pd_unit):
    scenario, vehicle, run, sys = pd_unit
    x, t = run.x0 + 0.02, 0.8
    r = np.array([0.01, -0.02, 0.03, 0.1, 0.2, -0.3])
    u = np.concatenate([np.zeros(6), r])
    np.testing.assert_allclose(sys.output(t, x, u)[:6], sys.output(t, x, np.zeros(12))[:6] - r,
                               rtol=1e-12, atol=1e-15)


def test_linearize_method_uses_fwmav_jacobian_and_agrees_with_python_control_differences(
        pd_unit):
    import control
    scenario, vehicle, _, _ = pd_unit
    sys = fc.closed_loop_system(scenario, vehicle, at="hover")
    point = fc.trim(scenario, vehicle)
    ours = sys.linearize(point)
    reference = fc.linearize(scenario, vehicle)
    np.testing.assert_array_equal(ours.A, reference.A)
    assert ours.state_labels == reference.state_labels
    assert control.linearize(sys, point.states, point.inputs).A.tolist() == ours.A.tolist()
    theirs = control.NonlinearIOSystem.linearize(sys, point.states, point.inputs)  # eps 1e-6
    scale = np.abs(ours.A).max()
    np.testing.assert_allclose(theirs.A, ours.A, atol=1e-6 * scale)
    np.testing.assert_allclose(theirs.B, ours.B, atol=1e-6 * np.abs(ours.B).max())


def test_trim_along_the_reference_holds_the_reference_point_with_thrust_of_size_mg(pd_unit):
    scenario, vehicle, _, _ = pd_unit
    t = 0.3
    point = fc.trim(scenario, vehicle, at=t)
    value = sinusoid(t, scenario.reference)[0]
    assert np.abs(value[:3]).min() > 0.1        # a tilted attitude, away from hover
    np.testing.assert_allclose(point.states[POSE], value, rtol=1e-12)
    np.testing.assert_allclose(point.states[[3, 4, 5, 9, 10, 11]], 0.0, atol=1e-12)
    np.testing.assert_allclose(point.outputs[:6], 0.0, atol=1e-12)           # e_*
    assert np.linalg.norm(point.outputs[9:12]) == pytest.approx(vehicle.mass * vehicle.gravity,
                                                               rel=1e-12)
    assert np.abs(point.result.residual).max() < 1e-9
    tilted = fc.linearize(scenario, vehicle, at=t)
    assert not np.allclose(tilted.A, fc.linearize(scenario, vehicle).A)  # T(q), R(q) enter


def test_bad_operating_points_and_plain_python_controllers_are_config_errors(pd_unit):
    scenario, vehicle, _, _ = pd_unit
    for at in ("cruise", float("nan"), True):
        with pytest.raises(ConfigError, match="at must be"):
            fc.linearize(scenario, vehicle, at=at)
    with pytest.raises(ConfigError, match="held at a point"):
        fc.trim(scenario, vehicle, at=None)
    with pytest.raises(ConfigError, match="no output 'e_foo'"):
        fc.closed_loop_system(scenario, vehicle, outputs=["e_foo"])
    python = load_scenario(ROOT / "examples" / "custom_controller" / "realistic-pd-python.toml")
    with pytest.raises(ConfigError, match="plain Python"):
        fc.closed_loop_system(python, vehicle)


def test_fwmav_control_does_not_import_python_control_until_a_system_is_made():
    code = "import sys, fwmav.control; assert 'control' not in sys.modules, 'imported'"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_import_control_inside_fwmav_control_is_python_control_not_fwmav_control():
    from fwmav.control.iosystem import python_control
    ct = python_control()
    assert ct is sys.modules["control"] and ct is not fc
    assert "fwmav" not in Path(ct.__file__).parts and hasattr(ct, "NonlinearIOSystem")


def test_python_control_simulates_the_closed_loop_system_as_fwmav_simulate_does(pd_unit):
    import control
    from fwmav import simulate
    scenario, vehicle, run, sys = pd_unit
    fine = load_scenario("paper-pd", {"scenario.output_step": 0.001})
    result = simulate(fine, vehicle, duration=0.05, rtol=1e-10)
    response = control.input_output_response(
        sys, result.t, np.zeros((12, result.t.size)), run.x0, solve_ivp_method="LSODA",
        solve_ivp_kwargs=dict(rtol=1e-10, atol=1e-12))
    for i, name in enumerate(sys.output_labels):
        scale = np.abs(result[name]).max()
        assert np.abs(response.outputs[i] - result[name]).max() <= 1e-8 * scale, name
