"""The flapping wings as a plant: allocation, wingbeats, and the averaged counterpart."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.components import Context
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.flapping.layout import CYCLE_SIZE, C_LEFT, C_RIGHT, W_AMPLITUDE, W_BIAS
from fwmav.vehicle.flapping.plant import (AveragedFlapping, FlappingWings, allocate,
                                          averaged_wrench, flapping_wrench)
from fwmav.vehicle.kinematics import euler_trig
from fwmav.vehicle.model import load_vehicle

F = 34.0


@pytest.fixture(scope="module")
def plant():
    vehicle = load_vehicle("flapping-hummingbird")
    sc = load_scenario("flapping-hover")
    values = FlappingWings.values(sc.plant_table, Context(sc, vehicle, sc.initial, None))
    return vehicle, values


def _args(values):
    return (values["geometry"], np.asarray(values["rotation"], float), values["hover"],
            values["inverse"], np.asarray(values["limits"], float), np.empty(CYCLE_SIZE),
            np.empty(6))


def _wingbeat_mean(law, values, x, u, n=2048):
    """The mean over one wingbeat of ``law``'s wrench on a body frozen at ``x``."""
    trig = euler_trig(x[0:3])
    out = np.zeros(6)
    for t in (np.arange(n) + 0.5) / (n * F):
        torque, force = law(t, x, trig, u, *_args(values))
        out += np.concatenate([force, torque])
    return out / n


def test_the_wingbeat_mean_of_the_wings_is_the_averaged_plant(plant):
    vehicle, values = plant
    rng = np.random.default_rng(4)
    for _ in range(2):
        x = np.zeros(12)
        x[0:3], x[3:6], x[9:12] = rng.normal(0, 0.1, 3), rng.normal(0, 1.0, 3), \
            rng.normal(0, 0.3, 3)
        u = np.array([*rng.normal(0, 2e-4, 3), 0.0, 0.0, -vehicle.mass * vehicle.gravity])
        torque, force = averaged_wrench(0.0, x, euler_trig(x[0:3]), u, *_args(values))
        averaged = np.concatenate([force, torque])
        np.testing.assert_allclose(_wingbeat_mean(flapping_wrench, values, x, u), averaged,
                                   rtol=0, atol=2e-3 * np.abs(averaged).max())


def test_the_allocation_makes_the_commanded_thrust_and_torques_at_hover(plant):
    vehicle, values = plant
    weight = vehicle.mass * vehicle.gravity
    # linear at hover: the torques to 3 %, the thrust to 2 % (its square law) a tenth off
    for thrust, torque in ((1.0, [2e-4, 0, 0]), (1.0, [0, 2e-4, 0]), (1.0, [0, 0, 1e-4]),
                           (1.0, [-1e-4, 1e-4, -5e-5]), (1.1, [0, 0, 0]), (0.9, [0, 0, 0])):
        u = np.array([*torque, 0.0, 0.0, -thrust * weight])
        mean = _wingbeat_mean(flapping_wrench, values, np.zeros(12), u)
        assert -mean[2] == pytest.approx(thrust * weight, rel=0.02)
        np.testing.assert_allclose(mean[3:], torque, atol=0.03 * 2e-4)


def test_kinematic_commands_stay_within_the_limits(plant):
    vehicle, values = plant
    stroke, split, _ = values["limits"]
    for u in (np.array([1.0, -1.0, 1.0, 0, 0, -10.0]), np.array([-1.0, 1.0, -1.0, 0, 0, 5.0])):
        amplitude, differential, bias, s = allocate(u, values["hover"], values["inverse"],
                                                    np.asarray(values["limits"], float))
        assert abs(s) <= split and abs(bias) <= 0.5 * stroke
        for wing in (amplitude + 0.5 * differential, amplitude - 0.5 * differential):
            assert 0 <= wing and abs(bias) + 0.5 * wing <= stroke + 1e-12
    _, _, _, _, _, cycle, _ = _args(values)
    flapping_wrench(0.3, np.zeros(12), euler_trig(np.zeros(3)), u, *(_args(values)[:5]), cycle,
                    np.empty(6))
    for base in (C_LEFT, C_RIGHT):
        assert abs(cycle[base + W_BIAS]) + 0.5 * cycle[base + W_AMPLITUDE] <= stroke + 1e-12


def test_the_wings_change_only_at_stroke_reversal_so_the_loop_samples_a_whole_multiple():
    with pytest.raises(ConfigError, match="sample_rate to a whole multiple of 34 Hz"):
        simulate(load_scenario("flapping-hover", {"plant.model": "flapping",
                                                  "control.sample_rate": 50.0,
                                                  "scenario.output_step": 0.02}))
    with pytest.raises(ConfigError, match="no \\[vehicle.flapping\\] table"):
        simulate("flapping-hover", "hummingbird-robot", duration=3 / 34)
    assert AveragedFlapping.needs_wingbeat_sampling is False


def test_flapping_hover_on_the_averaged_wings_holds_the_point():
    result = simulate(load_scenario("flapping-hover", {"plant.model": "flapping-averaged"}))
    assert result.status == 0
    late = result.t > 5.0
    for axis in ("x", "y", "z"):
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.01       # m, from 1 cm
    for axis in ("roll", "pitch", "yaw"):
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.01       # rad, from 0.05


def test_flapping_hover_on_the_beating_wings_holds_the_point():
    result = simulate("flapping-hover")
    assert result.status == 0
    late = result.t > 5.0
    for axis in ("x", "y", "z"):
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.01       # m, from 1 cm
    for axis in ("roll", "yaw"):     # the recorded pitch is the wingbeat's phase at reversal
        assert np.abs(result[f"e_{axis}"][late]).max() < 0.01


def test_the_paper_s_kind_of_trajectory_is_tracked_on_both_plants():
    for plant in ("flapping", "flapping-averaged"):
        result = simulate(load_scenario("flapping-model-based", {"plant.model": plant}))
        assert result.status == 0
        late = result.t > 5.0
        for axis in ("x", "y", "z"):       # of a 0.1 m sinusoid
            assert np.sqrt(np.mean(result[f"e_{axis}"][late] ** 2)) < 0.01
        assert np.sqrt(np.mean(result["e_yaw"][late] ** 2)) < 0.03      # of 0.2 rad


def test_with_kinematic_commands_the_wings_fly_the_inputs_as_the_allocation_would(plant):
    vehicle, values = plant
    args = _args(values)
    kinematic = np.asarray(values["limits"], float).copy()
    kinematic[2] = 1.0                                    # [plant] commands = "kinematics"
    x = np.zeros(12)
    x[3:6], x[9:12] = [0.5, -0.3, 0.2], [0.1, 0.0, -0.2]
    trig = euler_trig(x[0:3])
    for u in (np.array([2e-4, -1e-4, 5e-5, 0, 0, -0.13]),
              np.array([1.0, -1.0, 1.0, 0, 0, -10.0])):
        k = allocate(u, values["hover"], values["inverse"], args[4])
        for t in (0.003, 0.017):
            by_allocation = flapping_wrench(t, x, trig, u, *args)
            direct = flapping_wrench(t, x, trig, np.array([*k, 0.0, 0.0]), *args[:4], kinematic,
                                     *args[5:])
            np.testing.assert_array_equal(np.ravel(direct), np.ravel(by_allocation))
    # beyond the limits the direct commands are held within them as well
    far = flapping_wrench(0.01, x, trig, np.array([9.0, 9.0, 9.0, 9.0, 0, 0]), *args[:4],
                          kinematic, *args[5:])
    assert np.all(np.isfinite(np.ravel(far)))
    cycle, stroke = args[5], values["limits"][0]
    for base in (C_LEFT, C_RIGHT):
        assert abs(cycle[base + W_BIAS]) + 0.5 * cycle[base + W_AMPLITUDE] <= stroke + 1e-12


@pytest.mark.parametrize("model", ["flapping", "flapping-averaged"])
def test_at_four_samples_a_wingbeat_the_command_of_each_reversal_holds_for_the_wingbeat(model):
    n = 4
    result = simulate(load_scenario("flapping-hover", {
        "plant.model": model, "control.sample_rate": n * F,
        "scenario.output_step": 1 / (n * F)}), duration=12 / F)
    assert result.succeeded
    axes = ("roll", "pitch", "yaw", "z")
    applied = np.column_stack([result[f"u_applied_{a}"] for a in axes])[:-1]
    commanded = np.column_stack([result[f"u_{a}"] for a in axes])[:-1]
    beats = applied.reshape(12, n, len(axes))           # the samples of each wingbeat
    assert np.array_equal(beats, np.repeat(beats[:, :1], n, axis=1))
    assert np.array_equal(beats[:, 0], commanded.reshape(12, n, len(axes))[:, 0])
    assert np.all(np.ptp(commanded.reshape(12, n, len(axes)), axis=1).max(0) > 0)
    assert np.all(np.ptp(beats[:, 0], axis=0) > 0)       # and changes from one to the next


def test_a_field_of_the_wingbeat_mean_is_refused_on_the_beating_wings():
    with pytest.raises(ConfigError, match="no field 'plant.panels'"):
        load_scenario("flapping-hover", {"plant.panels": 4})
    assert load_scenario("flapping-hover", {"plant.model": "flapping-averaged",
                                            "plant.panels": 4}).plant_table.panels == 4
