"""The flapping vehicle's free flight in vacuum against MuJoCo: the same torso, parts and
joint axes built as an MJCF model (mujoco_reference.py, written apart from fwmav's
multibody code), the joints imposed (prescribed wings) or driven by their motors, the base
integrated by RK4 from MuJoCo's mass matrix and bias forces. fwmav flies the shipped
``flapping-vacuum`` scenario; body position and attitude agree over 20 wingbeats."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.flapping.dynamics import pack_drive
from fwmav.vehicle.flapping.layout import cycle_from_commands
from fwmav.vehicle.model import load_vehicle

from mujoco_reference import motor_flight, parts_of, prescribed_flight

VEHICLE = load_vehicle("flapping-hummingbird")
F = VEHICLE.flapping.wingbeat_frequency
WINGBEATS = 20
PER_OUTPUT = 100           # flapping-vacuum records 100 times a wingbeat


def _pose(result):
    return (np.stack([result[a] for a in ("x", "y", "z")], 1),
            np.stack([result[a] for a in ("roll", "pitch", "yaw")], 1))


def _agree(result, reference, steps):
    """fwmav's recorded pose against MuJoCo's at the same instants, relative to the
    largest excursion of each."""
    every = steps // PER_OUTPUT
    np.testing.assert_allclose(reference["t"][::every], result.t, rtol=0, atol=1e-12)
    position, attitude = _pose(result)
    for ours, theirs in ((position, reference["position"][::every]),
                         (attitude, reference["euler"][::every])):
        scale = np.abs(theirs).max()
        assert scale > 1e-4                                # the body moved
        assert np.abs(ours - theirs).max() < 1e-6 * scale


# With a split cycle the stroke's acceleration jumps at the reversals: the loop stops its
# steps there, and evaluates each interval's ends from inside it (reading the far side of the
# jump left 1.4e-7 rad of yaw in 10 wingbeats).
@pytest.mark.parametrize("amplitude, differential, bias, split", [
    (2.1707, 0.0, 0.0, 0.0), (2.2, 0.1, 0.05, 0.05)], ids=["hover", "every-command"])
def test_the_prescribed_wings_move_the_body_as_in_mujoco(amplitude, differential, bias, split):
    scenario = load_scenario("flapping-vacuum", {
        "attitude.command": [amplitude, differential, bias],
        "position.command": [split, 0.0, 0.0]})
    result = simulate(scenario)
    assert result.status == 0
    k = VEHICLE.flapping.kinematics
    cycle = cycle_from_commands(0.0, F, amplitude, k.pitch_amplitude, k.rotation_sharpness,
                                differential=differential, bias=bias, split_cycle=split,
                                phase=k.rotation_phase)
    steps = 2000               # the reference converged to 1e-10 (position), 4e-9 (attitude)
    _agree(result, prescribed_flight(parts_of(VEHICLE), cycle, WINGBEATS / F, steps), steps)


def test_the_motor_driven_wings_move_the_body_as_in_mujoco():
    volts = 10.0
    scenario = load_scenario("flapping-vacuum", {
        "plant.model": "flapping-motor", "attitude.command": [volts, 0.0, 0.0],
        "scenario.rtol": 1e-9})
    result = simulate(scenario)
    assert result.status == 0
    steps = 4000               # the reference converged to 1.3e-7 (position), 8e-9 (attitude)
    reference = motor_flight(parts_of(VEHICLE), VEHICLE, pack_drive(0.0, F, volts),
                             np.zeros(8), WINGBEATS / F, steps)
    _agree(result, reference, steps)
    every = steps // PER_OUTPUT
    ours = np.stack([result[f"plant.wings[{i}]"] for i in (0, 2, 4, 6)], 1)
    theirs = reference["wings"][::every][:, [0, 2, 4, 6]]
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-6 * np.abs(theirs).max())
