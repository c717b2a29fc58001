"""The dynamic kinematics: Lagrange's equations of the wing, the motor-driven stroke near
resonance, the passive rotation between its stops and the filtered split cycle."""
import dataclasses

import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.vehicle.flapping.multibody import assemble
from fwmav.vehicle.flapping.dynamics import (A_DAMPING, A_FRICTION, A_KT, A_STOP, energy,
                                             integrate, pack_actuator, pack_drive,
                                             tethered_dynamic)
from fwmav.vehicle.flapping.layout import G_RHO, pack_geometry

from flapping_cases import TABLE, VEHICLE

F = TABLE.wingbeat_frequency
HOVER_VOLTAGE = 9.3          # Flappy's flight controller (Fei et al. 2019)


@pytest.fixture(scope="module")
def hover():
    return tethered_dynamic(VEHICLE, HOVER_VOLTAGE)


def test_a_free_wing_without_air_motor_friction_or_stops_keeps_its_energy():
    g = pack_geometry(VEHICLE)
    g[G_RHO] = 0.0
    act = pack_actuator(VEHICLE)
    act[[A_KT, A_DAMPING, A_FRICTION]] = 0.0
    act[A_STOP] = 10.0
    x = np.array([0.3, 40.0, 0.2, -60.0, -0.5, 25.0, -0.1, 80.0])
    before = energy(x, g, act)
    integrate(x, pack_drive(0.0, F, 0.0), g, act, 0.0, 1e-6, 20000, 1, np.empty((1, 8)))
    assert energy(x, g, act) == pytest.approx(before, rel=1e-9)
    assert np.abs(x).max() > 1.0                          # it did move


def test_flappys_parts_make_the_stroke_resonate_near_the_wingbeat_frequency():
    m_sys, h = np.empty((10, 10)), np.empty(10)
    assemble(np.zeros(3), np.zeros(8), pack_geometry(VEHICLE), m_sys, h)
    a = TABLE.actuator
    inertia = m_sys[6, 6] + a.gear_ratio ** 2 * a.efficiency * a.rotor_inertia
    # 35 Hz with the URDF's parts and the rotor, no tuning: 34 Hz flaps on resonance
    assert np.sqrt(a.stroke_spring / inertia) / (2 * np.pi) == pytest.approx(F, rel=0.05)


def test_flappys_hover_voltage_flaps_near_its_hover_amplitude_and_weight(hover):
    amplitude = np.degrees(hover.amplitude)
    assert amplitude[0] == pytest.approx(amplitude[1]) and 115 < amplitude[0] < 145
    weight = VEHICLE.mass * VEHICLE.gravity
    assert 0.75 * weight < -hover.mean[2] < 1.1 * weight


def test_the_passive_rotation_rests_on_its_stops_mid_stroke_and_flips_at_reversal(hover):
    phi, dphi, psi = hover.state[:, 0], hover.state[:, 1], hover.state[:, 2]
    mid = np.abs(phi) < 0.2                                  # the middle of either half-stroke
    assert np.abs(np.abs(psi[mid]) - TABLE.rotation_limit).max() < np.radians(4)
    assert (np.sign(psi[mid]) == -np.sign(dphi[mid])).all()  # leading edge first
    np.testing.assert_allclose(hover.state[:, 4:], hover.state[:, :4], atol=1e-9)   # mirrored


def test_doubling_the_steps_changes_the_mean_thrust_by_less_than_1e_4():
    coarse = tethered_dynamic(VEHICLE, HOVER_VOLTAGE, cycles=30, steps=2000)
    fine = tethered_dynamic(VEHICLE, HOVER_VOLTAGE, cycles=30, steps=4000)
    assert fine.mean[2] == pytest.approx(coarse.mean[2], rel=1e-4)      # 7.9e-5 measured
    assert fine.amplitude[0] == pytest.approx(coarse.amplitude[0], rel=1e-5)


def test_the_wing_filters_the_split_cycle_of_the_voltage_but_keeps_its_yaw_sign():
    result = tethered_dynamic(VEHICLE, HOVER_VOLTAGE, split_cycle=0.1, cycles=30)
    t = result.t
    for column, commanded in ((0, 0.4), (4, 0.6)):           # left 0.5 − s, right 0.5 + s
        phi = result.state[:, column]
        fraction = ((t[np.argmin(phi)] - t[np.argmax(phi)]) * F) % 1
        assert abs(fraction - 0.5) < 0.3 * abs(commanded - 0.5)
        assert np.sign(fraction - 0.5) == np.sign(commanded - 0.5)
    assert result.mean[5] > 0


def test_a_vehicle_without_an_actuator_has_no_dynamic_kinematics():
    bare = dataclasses.replace(VEHICLE, flapping=TABLE.model_copy(update={"actuator": None}))
    with pytest.raises(ConfigError, match="no \\[vehicle.flapping.actuator\\]"):
        pack_actuator(bare)
