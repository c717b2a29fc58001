"""Actuator models: dead zone, saturation and first-order lag (fwmav.vehicle.actuators)."""
import numpy as np

from fwmav.vehicle.actuators import actuator_output, dead_zone, saturate


def test_dead_zone_is_zero_inside_and_shifted_outside():
    u = np.array([-3.0, -1.0, -0.5, 0.0, 0.5, 2.0])
    out = dead_zone(u, np.full(6, 1.0))
    np.testing.assert_array_equal(out, [-2.0, 0.0, 0.0, 0.0, 0.0, 1.0])


def test_dead_zone_of_zero_width_is_identity():
    u = np.random.default_rng(0).normal(size=6)
    np.testing.assert_array_equal(dead_zone(u, np.zeros(6)), u)


def test_saturation_clips_each_axis_to_its_limit():
    u = np.array([-5.0, 5.0, 0.3, -0.3, 2.0, -2.0])
    limit = np.array([1.0, 1.0, 1.0, 1.0, np.inf, 0.5])
    np.testing.assert_array_equal(saturate(u, limit), [-1.0, 1.0, 0.3, -0.3, 2.0, -0.5])


def test_without_lag_state_the_applied_input_is_the_shaped_command():
    u = np.array([3.0, -0.1, 0.0, 1.0, -4.0, 0.2])
    width = np.full(6, 0.2)
    limit = np.full(6, 2.0)
    applied, rate = actuator_output(u, np.empty(0), width, limit, np.zeros(6))
    np.testing.assert_array_equal(applied, saturate(dead_zone(u, width), limit))
    np.testing.assert_array_equal(rate, 0.0)


def test_lag_state_is_applied_and_relaxes_towards_the_command():
    u = np.full(6, 1.0)
    state = np.array([0.0, 2.0, 1.0, 0.0, 0.0, 0.0])
    tau = np.array([0.01, 0.01, 0.01, 0.0, 0.02, 0.02])
    applied, rate = actuator_output(u, state, np.zeros(6), np.full(6, np.inf), tau)
    np.testing.assert_array_equal(applied[:3], state[:3])
    assert applied[3] == 1.0 and rate[3] == 0.0          # tau = 0: no lag on that axis
    np.testing.assert_allclose(rate[[0, 1, 2, 4]], [100.0, -100.0, 0.0, 50.0])
