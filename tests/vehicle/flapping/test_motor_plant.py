"""The motor-driven wings as a plant: the commands in volts, and hover in free flight."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.components import Context
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.flapping.dynamics import DRIVE_SIZE
from fwmav.vehicle.flapping.motor import (MotorWings, allocate_voltage, motor_motion,
                                          wingbeat_drive)
from fwmav.vehicle.flapping.motor_allocation import identify_motor

from flapping_cases import VEHICLE

F = VEHICLE.flapping.wingbeat_frequency
NAMES = ("geometry", "actuator", "hover", "inverse", "limits", "frequency")


@pytest.fixture(scope="module")
def plant():
    sc = load_scenario("flapping-motor-hover")
    values = MotorWings.values(sc.plant_table, Context(sc, VEHICLE, sc.initial, None))
    return {n: np.atleast_1d(np.asarray(values[n], float)) for n in NAMES}


def _hover_inputs(values):
    hover = values["hover"]
    return np.array([*hover[5:8], 0.0, 0.0, -hover[4]])


def test_the_drive_holds_over_the_wingbeat_and_stays_within_the_limits(plant):
    limits = plant["limits"]
    drive = np.empty(DRIVE_SIZE)
    for u in (np.array([1.0, -1.0, 1.0, 0, 0, -10.0]), np.array([-1.0, 1.0, -1.0, 0, 0, 5.0])):
        for t in (10.01 / F, 10.99 / F):                # the 11th wingbeat
            wingbeat_drive(t, u, plant["hover"], plant["inverse"], limits,
                           plant["frequency"][0], drive)
            assert drive[0] == pytest.approx(10 / F, abs=1e-15)
        left, right = drive[2:5], drive[5:8]
        assert abs(left[2] - 0.5) <= limits[1] + 1e-15 and left[2] + right[2] == 1.0
        for wing in (left, right):
            assert wing[0] >= 0 and abs(wing[1]) + wing[0] <= limits[0] + 1e-12


def test_with_kinematic_commands_the_wings_fly_the_voltages_as_the_allocation_would(plant):
    direct = plant["limits"].copy()
    direct[2] = 1.0                                    # [plant] commands = "kinematics"
    x = np.zeros(12)
    x[3:6], x[9:12] = [0.5, -0.3, 0.2], [0.1, 0.0, -0.2]
    trig = tuple(np.ravel([[np.sin(a), np.cos(a)] for a in x[0:3]]))
    wings = identify_motor(VEHICLE, 18.0).hover_state
    for u in (np.array([2e-4, -1e-4, 5e-5, 0, 0, -0.13]), np.array([1.0, -1.0, 1.0, 0, 0, -10.0])):
        volts = np.array([*allocate_voltage(u, plant["hover"], plant["inverse"],
                                            plant["limits"]), 0.0, 0.0])
        for t in (0.003, 0.017):
            out = []
            for inputs, limits in ((u, plant["limits"]), (volts, direct)):
                rate = np.empty(8)
                args = [plant[n] for n in NAMES[:4]] + [limits, plant["frequency"][0],
                                                        VEHICLE.gravity]
                motion = motor_motion(t, x, trig, inputs, np.zeros(6), wings, rate, *args,
                                      np.empty(DRIVE_SIZE), np.empty(10), np.empty((10, 10)),
                                      np.empty(10), np.empty(13), np.empty(1))
                out.append(np.concatenate([np.ravel(motion), rate]))
            np.testing.assert_array_equal(out[0], out[1])


def test_the_drive_changes_at_stroke_reversal_only_so_the_loop_samples_a_whole_multiple():
    with pytest.raises(ConfigError, match="flapping-motor plant .* sample_rate to a whole "
                                          "multiple of 34 Hz"):
        simulate(load_scenario("flapping-motor-hover", {"control.sample_rate": 50.0,
                                                        "scenario.output_step": 0.02}))


def test_flapping_motor_hover_holds_the_point_from_its_periodic_start():
    result = simulate("flapping-motor-hover")
    assert result.status == 0
    allocation = identify_motor(VEHICLE, 18.0)
    start = [result[f"plant.wings[{i}]"][0] for i in range(8)]
    np.testing.assert_array_equal(start, allocation.hover_state)
    late = result.t > 5.0
    for axis in ("x", "y", "z"):
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.005      # m, from 1 cm
    for axis in ("roll", "yaw"):     # the recorded pitch is the wingbeat's phase at its start
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.02       # rad, from 0.05
    # the wings keep beating about hover: the left stroke's rate at the samples
    assert np.abs(result["plant.wings[1]"][late] / allocation.hover_state[1] - 1).max() < 0.2


def test_at_four_samples_a_wingbeat_the_drive_of_each_reversal_holds_for_the_wingbeat():
    result = simulate(load_scenario("flapping-motor-hover", {
        "control.sample_rate": 136.0, "scenario.output_step": 1 / 136}), duration=6 / 34)
    assert result.succeeded
    for axis in ("roll", "pitch", "yaw", "z"):
        beats = np.asarray(result[f"u_applied_{axis}"])[:-1].reshape(6, 4)
        assert np.array_equal(beats, np.repeat(beats[:, :1], 4, axis=1)), axis
