"""The actuators are a component: the scenario's [actuators] a built-in, a user's in its place."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.model import load_vehicle

AXES = ("roll", "pitch", "yaw", "x", "y", "z")
HALF = '''
from pydantic import Field

from fwmav.components import Actuator, Param, compiled
from fwmav.schema import Positive, Table


class GainTable(Table):
    gain: Positive = Field(0.5, description="applied input per unit of command")


@compiled
def scaled(t, x, trig, u, gain):
    return ((gain * u[0], gain * u[1], gain * u[2]), (gain * u[3], gain * u[4], gain * u[5]))


class Half(Actuator):
    Table = GainTable
    parameters = {"gain": Param((), "applied input per unit of command")}
    update = scaled
'''


def test_a_user_actuator_equal_to_the_built_in_computes_the_same(tmp_path):
    (tmp_path / "mine.py").write_text(
        "from fwmav.vehicle.actuators import FirstOrder\n\n\n"
        "class Mine(FirstOrder):\n    name = 'mine'\n")
    ref = f"{tmp_path / 'mine.py'}:Mine"
    for base in ("realistic-pd",):     # with limits, a dead zone and a lag
        user = simulate(load_scenario(base, {"actuators.model": ref}), duration=0.5)
        built_in = simulate(base, duration=0.5)
        for k in built_in.signals:
            np.testing.assert_array_equal(user.signals[k], built_in.signals[k],
                                          err_msg=f"{base} {k}")


def test_a_user_actuator_shapes_what_the_plant_receives(tmp_path):
    (tmp_path / "half.py").write_text(HALF)
    ref = f"{tmp_path / 'half.py'}:Half"
    sc = load_scenario("paper-pd", {"actuators.model": ref, "actuators.gain": 0.5})
    # its own table replaces the built-in's: the built-in's keys are refused
    with pytest.raises(ConfigError, match="torque_limit"):
        load_scenario("paper-pd", {"actuators.model": ref, "actuators.torque_limit": 1.0})
    with pytest.raises(ConfigError, match="torque_limit"):
        load_scenario("realistic-pd", {"actuators.model": ref})
    result = simulate(sc, duration=0.5)
    assert result.status == 0
    for a in AXES:
        np.testing.assert_allclose(result[f"u_applied_{a}"], 0.5 * result[f"u_{a}"],
                                   rtol=1e-15, atol=0)
    assert not any(n.startswith("actuator.") for n in build_run(sc, load_vehicle(
        "hummingbird-robot")).state_names)


def test_the_lag_states_start_settled_at_the_first_command_and_exist_only_with_a_lag():
    vehicle = load_vehicle("hummingbird-robot")
    lagged = build_run(load_scenario("realistic-pd"), vehicle)
    at = lagged.states("actuator.lag")
    assert at.stop - at.start == 6 and at.stop == lagged.x0.size     # last in x
    u0, _ = lagged.loop.control_values(0.0, lagged.x0, lagged.x0, lagged.p,
                                       np.zeros(lagged.x0.size))
    act = lagged.scenario.actuators
    shaped = np.sign(u0) * np.maximum(np.abs(u0) - act.dead_zone, 0.0)     # the dead zone
    assert np.any(shaped != u0)
    np.testing.assert_array_equal(lagged.x0[at], np.clip(shaped, -act.limit, act.limit))
    plain = build_run(load_scenario("paper-pd"), vehicle)
    assert not any(n.startswith("actuator") for n in plain.state_names)
