"""Hover and the allocation in volts of the motor-driven wings, and the body's periodic motion."""
import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.vehicle.flapping.dynamics import tethered_dynamic
from fwmav.vehicle.flapping.motor_allocation import (FLAPPY, FLAPPY_SCALE, body_oscillation,
                                                     identify_motor)

from flapping_cases import VEHICLE

LIMIT = 18.0                 # V
WEIGHT = VEHICLE.mass * VEHICLE.gravity


@pytest.fixture(scope="module")
def allocation():
    return identify_motor(VEHICLE, LIMIT)


def test_the_hover_voltage_supports_the_weight_also_when_driven_from_rest(allocation):
    assert -allocation.hover_wrench[2] == pytest.approx(WEIGHT, rel=1e-10)
    assert 0 < allocation.hover_voltage < LIMIT
    from_rest = tethered_dynamic(VEHICLE, allocation.hover_voltage, cycles=40)
    assert -from_rest.mean[2] == pytest.approx(WEIGHT, rel=1e-8)
    # the hover state is where the periodic motion is at the start of a wingbeat
    np.testing.assert_allclose(from_rest.final, allocation.hover_state, rtol=0,
                               atol=1e-6 * np.abs(allocation.hover_state).max())


def test_each_drive_command_acts_on_its_own_axis_with_flappy_s_sign(allocation):
    b = allocation.sensitivity
    diagonal = np.diag(b)
    assert (diagonal > 0).all()              # more thrust, roll right, pitch up, yaw right
    off = b - np.diag(diagonal)
    # the voltage pitches by the thrust's lever (the centre of mass 0.13 mm forward of the
    # hinges), less the forward shift of the mean stroke a stronger drive gives
    lever = -VEHICLE.flapping.centre_of_mass[0] * b[0, 0]
    assert 0.5 * abs(lever) < -off[2, 0] < abs(lever)
    off[2, 0] = 0.0
    # the rest within 5e-4 column by column: through the same offset the split cycle rolls by
    # 4e-4 and the differential yaws by 1e-4 of their own axes (1e-6 with the centre of mass
    # under the hinges)
    assert (np.abs(off) < 5e-4 * diagonal[None, :]).all()
    # in Flappy's commands (its roll δ is half of fwmav's differential): thrust 1.21, roll
    # 1.20, pitch 1.78, yaw 2.05 times Flappy's identified sensitivities
    ratio = diagonal * np.asarray(FLAPPY_SCALE) / np.asarray(FLAPPY)
    assert ((0.8 < ratio) & (ratio < 2.5)).all()


def test_the_sensitivities_are_the_slopes_of_the_tethered_means(allocation):
    h = 0.2
    up = tethered_dynamic(VEHICLE, allocation.hover_voltage, differential=h, cycles=12,
                          start=allocation.hover_state).mean
    down = tethered_dynamic(VEHICLE, allocation.hover_voltage, differential=-h, cycles=12,
                            start=allocation.hover_state).mean
    # twice the identification's step: the third-order term leaves 0.7 %
    assert (up[3] - down[3]) / (2 * h) == pytest.approx(allocation.sensitivity[1, 1],
                                                        rel=1e-2)
    assert "Flappy" in allocation.table()


def test_a_vehicle_that_needs_more_than_the_voltage_limit_is_refused():
    with pytest.raises(ConfigError, match=r"within the voltage limit 8 V: they lift 0\.0"):
        identify_motor(VEHICLE, 8.0)


def test_wings_the_motor_would_drive_past_their_stroke_limit_to_hover_are_refused(tmp_path):
    from fwmav.vehicle.model import DATA_DIR, load_vehicle
    text = (DATA_DIR / "flapping-hummingbird.toml").read_text()
    path = tmp_path / "short-wings.toml"
    path.write_text(text.replace("length = 0.07 ", "length = 0.031 ", 1))
    with pytest.raises(ConfigError, match=r"only with a stroke of ±2\d\d deg, beyond the stroke "
                                          r"limit ±93\.4 deg"):
        identify_motor(load_vehicle(path), LIMIT)


def test_the_body_s_periodic_motion_integrates_a_sinusoidal_wrench():
    f, m, n = 34.0, 0.012, 400
    inertia = np.diag([4e-6, 3e-6, 2e-6])
    t = np.arange(n) / (n * f)
    w = 2 * np.pi * f
    wrench = np.zeros((n, 6))
    wrench[:, 0] = 0.3 + np.cos(w * t)                  # N, its mean does not move the body
    wrench[:, 4] = 2e-3 * np.sin(2 * w * t)             # N m
    motion = body_oscillation(wrench, f, m, inertia)
    np.testing.assert_allclose(motion[:, 9], np.sin(w * t) / (m * w), atol=1e-12)
    np.testing.assert_allclose(motion[:, 6], -np.cos(w * t) / (m * w ** 2), atol=1e-12)
    np.testing.assert_allclose(motion[:, 4], -2e-3 * np.cos(2 * w * t) / (3e-6 * 2 * w),
                               atol=1e-12)
    np.testing.assert_allclose(motion[:, 1], -2e-3 * np.sin(2 * w * t) / (3e-6 * 4 * w * w),
                               atol=1e-12)
    assert np.abs(motion[:, [0, 2, 3, 5, 7, 8, 10, 11]]).max() < 1e-15


def test_every_entry_is_the_slope_of_fwmav_tethered_drive_motor_over_the_same_steps(
        allocation, tmp_path):
    # the command a user runs, from rest (20 wingbeats settled, the next one's mean), against
    # the identification's warm-started periodic wingbeats: central differences over the
    # identification's steps (0.1 V, 0.1 V, 0.1 V, 0.01). Over smaller steps the slopes
    # scatter (roll: 5.31e-4 at 0.05 V, 5.81e-4 at 0.02 V, against 5.46e-4): the mean wrench
    # is not smooth at that scale (docs/flapping-model.md, "Allocation in volts")
    import csv

    from fwmav.cli import main
    from fwmav.vehicle.flapping.motor_allocation import STEPS

    v = allocation.hover_voltage

    def mean(name, option, value):
        out = tmp_path / name
        commands = {"--voltage": v, option: value + (v if option == "--voltage" else 0.0)}
        main(["tethered", "flapping-hummingbird", "--drive", "motor", "--cycles", "1",
              "--out", str(out), *[a for k, x in commands.items() for a in (k, repr(x))]])
        w = np.array(list(csv.reader(open(out / "wrench.csv")))[-1][1:], dtype=float)
        return np.array([-w[2], w[3], w[4], w[5]])

    options = ("--voltage", "--voltage-differential", "--voltage-bias", "--split-cycle")
    slopes = np.column_stack([(mean(f"up{j}", o, h) - mean(f"down{j}", o, -h)) / (2 * h)
                              for j, (o, h) in enumerate(zip(options, STEPS))])
    b = allocation.sensitivity
    np.testing.assert_allclose(slopes, b, rtol=1e-8, atol=1e-9 * np.abs(np.diag(b)).max())
