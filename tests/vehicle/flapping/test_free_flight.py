"""The flapping vehicle in free flight, as the shipped scenarios fly it: momentum kept in
vacuum, the weight carried by the air's mean force in hover, and what is recorded inside
the wingbeat."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.kinematics import rotation_inertial_from_body
from fwmav.vehicle.model import load_vehicle

VEHICLE = load_vehicle("flapping-hummingbird")
F = VEHICLE.flapping.wingbeat_frequency
OUTPUTS = ("stroke_left", "stroke_right", "rotation_left", "rotation_right", "F_aero_x",
           "F_aero_y", "F_aero_z", "M_aero_x", "M_aero_y", "M_aero_z", "com_x", "com_y",
           "com_z")


@pytest.fixture(scope="module")
def vacuum():
    result = simulate("flapping-vacuum")
    assert result.status == 0
    return result


def _per_wingbeat(values, per=100):
    return values[:-1].reshape(-1, per, *values.shape[1:])


def test_in_vacuum_the_centre_of_mass_moves_uniformly(vacuum):
    t = vacuum.t
    com = np.stack([vacuum[f"com_{a}"] for a in "xyz"], 1)
    fit = np.polynomial.polynomial.polyfit(t, com, 1)
    line = fit[0] + np.outer(t, fit[1])
    assert np.abs(com - line).max() < 1e-7                      # m
    assert np.abs(fit[1]).max() > 1e-3       # it does move: the wings' momentum at t = 0


def test_in_vacuum_the_body_s_mean_velocity_is_constant_and_roll_and_yaw_hardly_drift(vacuum):
    velocity = np.stack([vacuum[a] for a in ("vx", "vy", "vz")], 1)
    mean = _per_wingbeat(velocity).mean(1)
    assert np.abs(mean - mean[0]).max() < 1e-4                  # m/s
    for axis in ("roll", "yaw"):
        drift = np.degrees(np.diff(vacuum[axis][::100]))
        assert np.abs(drift).max() < 0.1                        # deg a wingbeat
    # while the body swings within each wingbeat
    swing = _per_wingbeat(vacuum["pitch"])
    assert np.ptp(swing, axis=1).min() > np.radians(2.0)


def test_in_vacuum_the_air_exerts_nothing_and_the_wings_beat_the_commanded_stroke(vacuum):
    for name in OUTPUTS[4:10]:
        assert np.abs(vacuum[name]).max() == 0.0
    stroke = vacuum["stroke_left"]
    assert np.ptp(stroke) == pytest.approx(2.1707, rel=1e-6)
    np.testing.assert_array_equal(stroke, vacuum["stroke_right"])
    assert np.abs(vacuum["rotation_left"]).max() == pytest.approx(
        VEHICLE.flapping.kinematics.pitch_amplitude, rel=1e-3)


def test_outputs_between_samples_are_the_plant_integrated_up_to_them(vacuum):
    # the same open-loop flight sampled once a wingbeat, recorded 100 times a wingbeat
    sparse = simulate(load_scenario("flapping-vacuum", {"control.sample_rate": F}))
    assert sparse.status == 0
    np.testing.assert_allclose(sparse.t, vacuum.t, rtol=0, atol=1e-15)
    for name in ("x", "z", "pitch", "roll", "com_x", "stroke_left"):
        scale = np.abs(vacuum[name]).max()
        np.testing.assert_allclose(sparse[name], vacuum[name], rtol=0, atol=1e-7 * scale)


def test_hovering_the_air_s_mean_force_carries_the_weight():
    result = simulate(load_scenario("flapping-hover", {"scenario.output_step": 1 / (50 * F)}))
    assert result.status == 0
    late = (result.t >= 5.0) & (result.t < 10.0)
    force = np.stack([result[f"F_aero_{a}"][late] for a in "xyz"], 1)
    angles = np.stack([result[a][late] for a in ("roll", "pitch", "yaw")], 1)
    inertial = np.array([rotation_inertial_from_body(q) @ f for q, f in zip(angles, force)])
    weight = VEHICLE.mass * VEHICLE.gravity
    assert -inertial[:, 2].mean() == pytest.approx(weight, rel=0.02)
    assert np.abs(inertial[:, :2].mean(0)).max() < 0.02 * weight


def test_free_the_same_wings_lift_less_than_held_and_the_free_mean_says_how_much():
    from fwmav.vehicle.flapping.allocation import identify
    from fwmav.vehicle.flapping.layout import cycle_from_commands
    from fwmav.vehicle.flapping.tethered import free_mean
    a = identify(VEHICLE)
    cycle = cycle_from_commands(0.0, F, a.hover_amplitude, a.pitch_amplitude, a.sharpness,
                                phase=a.phase)
    weight = VEHICLE.mass * VEHICLE.gravity
    free = -free_mean(VEHICLE, cycle)[2] / weight        # held: 1 at the hover amplitude
    # hovering on the beating wings, the thrust the allocation is asked for (its held means)
    result = simulate("flapping-hover")
    late = result.t > 5.0
    flown = weight / -result["u_z"][late].mean()
    assert 0.95 < flown < 0.99                          # free flight lifts 2-3 % less
    assert free == pytest.approx(flown, abs=0.005)


def test_a_split_cycle_s_reversals_between_samples_stop_the_steps_at_any_sample_rate():
    # the reversals at 0.4463 and 0.5537 of the wingbeat fall between samples at either rate;
    # open loop, the flight cannot depend on how often the controllers would run
    commands = {"attitude.command": [2.2, 0.1, 0.05], "position.command": [0.0537, 0.0, 0.0]}
    fine = simulate(load_scenario("flapping-vacuum", commands))
    coarse = simulate(load_scenario("flapping-vacuum", {**commands, "control.sample_rate": F}))
    assert fine.status == coarse.status == 0             # at rtol 1e-10
    for name in ("x", "y", "z", "roll", "pitch", "yaw"):
        scale = np.abs(fine[name]).max()
        np.testing.assert_allclose(coarse[name], fine[name], rtol=0, atol=1e-9 * scale)
