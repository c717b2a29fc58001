"""The composed right-hand side obeys the paper's closed-loop identities."""
import inspect

import numpy as np
import pytest

from fwmav.closed_loop import dynamics
from fwmav.closed_loop.layout import DQ, DQT, PLANT_SIZE, Q, QT

OBS_T = PLANT_SIZE           # the paper's position controller: its observer first
ATTITUDE_STATES = OBS_T + 3  # then the attitude controller's states
from fwmav.controllers.backstepping import tracking_errors
from fwmav.controllers.nn_output_feedback import nn_output_feedback_attitude
from fwmav.references import sinusoid
from fwmav.scenarios.model import PAPER_SCENARIOS, load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.attitude import inertia_matrix
from fwmav.vehicle.kinematics import rotation_inertial_from_body
from fwmav.vehicle.model import load_vehicle
from fwmav.vehicle.position import gravity_vector

rng = np.random.default_rng(11)


def random_state(run):
    x = run.x0.copy()
    x[:12] += rng.normal(scale=0.1, size=12)
    x[12:] += rng.normal(scale=0.5, size=x.size - 12)
    return x


def evaluated(run, x, t=0.7):
    dx = np.zeros_like(x)
    u, u_applied, d, d_hat = run.evaluate(t, x, dx)
    np.testing.assert_array_equal(u_applied, u)     # ideal actuators in the paper's scenarios
    return dx, u, d, d_hat


@pytest.fixture(scope="module")
def runs():
    vehicle = load_vehicle("hummingbird-robot")
    return {name: build_run(load_scenario(name), vehicle) for name in PAPER_SCENARIOS}


def test_output_feedback_controller_has_no_rate_argument():
    params = inspect.signature(nn_output_feedback_attitude.py_func).parameters
    assert list(params)[0] == "x1"
    assert not {"x2", "rate", "dq", "rates"} & set(params)


def test_output_feedback_controller_outputs_do_not_depend_on_true_rates(runs):
    run = runs["paper-nn-output-feedback"]
    x = random_state(run)
    dx_a, u_a, _, dh_a = evaluated(run, x)
    x_b = x.copy()
    x_b[DQ:DQ + 3] += np.array([3.0, -2.0, 5.0])      # change only the true rates x_r2
    dx_b, u_b, _, dh_b = evaluated(run, x_b)
    np.testing.assert_array_equal(u_a[:3], u_b[:3])
    np.testing.assert_array_equal(dh_a[:3], dh_b[:3])
    np.testing.assert_array_equal(dx_a[ATTITUDE_STATES:], dx_b[ATTITUDE_STATES:])  # observers, HGO, weights
    assert not np.array_equal(dx_a[Q:Q + 3], dx_b[Q:Q + 3])      # while the plant does move


def test_full_state_controller_does_depend_on_rates(runs):
    run = runs["paper-nn-full-state"]
    x = random_state(run)
    x_b = x.copy()
    x_b[DQ:DQ + 3] += 1.0
    assert not np.array_equal(evaluated(run, x)[1][:3], evaluated(run, x_b)[1][:3])


def test_model_based_loop_gives_error_dynamics_of_eq18_and_observer_of_eq15(runs):
    run = runs["paper-model-based"]
    x = random_state(run)
    t = 0.7
    dx, u, d, d_hat = evaluated(run, x, t)
    ref, dref, ddref = sinusoid(t, run.scenario.reference)
    g = run.scenario.attitude_gains
    e1, e2, _, dalpha = tracking_errors(x[Q:Q + 3], x[DQ:DQ + 3], ref[:3], dref[:3], ddref[:3],
                                        g["K1"])
    m = inertia_matrix(run.vehicle.inertia, x[Q:Q + 3])
    # M_r ė_r2 = −e_r1 − K2 e_r2 − D̃_r  (substituting (18) into (9))
    np.testing.assert_allclose(m @ (dx[DQ:DQ + 3] - dalpha),
                               -e1 - g["K2"] @ e2 - (d_hat[:3] - d[:3]), rtol=1e-9, atol=1e-12)
    # dD̂/dt = dê3/dt + K ė2 = K M_r⁻¹ (D − D̂)  (eq. 15 with Ḋ moved to the left)
    k = g["observer_gain"]
    dd_hat = dx[ATTITUDE_STATES:ATTITUDE_STATES + 3] + k @ (dx[DQ:DQ + 3] - dalpha)
    np.testing.assert_allclose(dd_hat, k @ np.linalg.solve(m, d[:3] - d_hat[:3]), rtol=1e-8)


@pytest.mark.parametrize("name", ["paper-pd", "paper-nn-output-feedback"])
def test_position_loop_commands_eq73_through_the_rotation(runs, name):
    run = runs[name]
    x = random_state(run)
    t = 1.3
    dx, u, d, d_hat = evaluated(run, x, t)
    ref, dref, ddref = sinusoid(t, run.scenario.reference)
    g = run.scenario.position_gains
    e1, e2, _, dalpha = tracking_errors(x[QT:QT + 3], x[DQT:DQT + 3], ref[3:], dref[3:],
                                        ddref[3:], g["K3"])
    mass = run.vehicle.mass
    r = rotation_inertial_from_body(x[Q:Q + 3])
    expected = -e1 - g["K4"] @ e2 - d_hat[3:] + gravity_vector(mass, run.vehicle.gravity) \
        + mass * dalpha
    np.testing.assert_allclose(r @ u[3:], expected, rtol=1e-10, atol=1e-12)
    # and the plant integrates M_t q̈ = R u + D − G (61)
    np.testing.assert_allclose(mass * dx[DQT:DQT + 3],
                               r @ u[3:] + d[3:] - gravity_vector(mass, run.vehicle.gravity),
                               rtol=1e-10, atol=1e-12)


def test_pd_loop_has_no_attitude_observer_estimate(runs):
    run = runs["paper-pd"]
    _, u, _, d_hat = evaluated(run, random_state(run))
    assert np.all(np.isnan(d_hat[:3])) and np.all(np.isfinite(d_hat[3:]))
    assert run.x0.size == ATTITUDE_STATES


def test_state_sizes_hold_every_integrated_state(runs):
    nodes = runs["paper-nn-full-state"].scenario.network.nodes
    assert runs["paper-model-based"].x0.size == 18
    assert runs["paper-nn-full-state"].x0.size == 18 + 3 * nodes
    assert runs["paper-nn-output-feedback"].x0.size == 24 + 3 * nodes
    assert OBS_T == 12
