"""The plant (its effectors) is a component: a user's replaces the paper's rigid body."""
from pathlib import Path

import numpy as np
import pytest

from fwmav import simulate
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.model import load_vehicle

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "custom_plant"
LAG = f"{EXAMPLE / 'motor_lag.py'}:MotorLag"
AXES = ("roll", "pitch", "yaw", "x", "y", "z")


def test_a_user_plant_equal_to_the_rigid_body_computes_the_same(tmp_path):
    (tmp_path / "mine.py").write_text(
        "from fwmav.vehicle.rigid_body import RigidBody\n\n\n"
        "class Mine(RigidBody):\n    name = 'mine'\n")
    ref = f"{tmp_path / 'mine.py'}:Mine"
    for base in ("realistic-pd",):     # sampled, with actuator limits and a lag
        user = simulate(load_scenario(base, {"plant.model": ref}), duration=0.5)
        built_in = simulate(base, duration=0.5)
        for k in built_in.signals:
            np.testing.assert_array_equal(user.signals[k], built_in.signals[k],
                                          err_msg=f"{base} {k}")


def test_plant_states_are_named_recorded_and_start_where_the_plant_says():
    sc = load_scenario(EXAMPLE / "realistic-model-based-lag.toml",
                       {"scenario.duration": 1.0, "scenario.output_step": 1e-3})
    vehicle = load_vehicle("hummingbird-robot")
    run = build_run(sc, vehicle)
    at = run.states("plant.wrench")
    names = [f"plant.wrench[{i}]" for i in range(6)]
    assert list(run.state_names[at]) == names
    np.testing.assert_array_equal(run.x0[at], [0, 0, 0, 0, 0, -vehicle.mass * vehicle.gravity])
    result = simulate(sc, vehicle)
    assert result.status == 0
    wrench = np.column_stack([result[n] for n in names])
    applied = np.column_stack([result[f"u_applied_{a}"] for a in AXES])
    # τ ẇ = u − w over each output step h, with u (the actuators' smooth output) taken as
    # its mean over the step: w' = e^(−h/τ) w + (1 − e^(−h/τ)) ū, to O(h²) in u.
    decay = np.exp(-(result.t[1] - result.t[0]) / sc.plant_table.time_constant)
    predicted = decay * wrench[:-1] + (1 - decay) * 0.5 * (applied[:-1] + applied[1:])
    late = result.t[1:] > 0.2
    scale = np.abs(applied[1:][late]).max(axis=0)
    miss = np.abs(wrench[1:][late] - predicted[late]).max(axis=0)
    assert np.all(miss < 0.02 * scale), miss / scale
    gap = np.abs(wrench[1:][late] - applied[1:][late]).max(axis=0)
    assert np.all(gap > 10 * miss)               # and it is not the applied input itself


def test_a_fast_effector_lag_converges_to_the_rigid_body():
    base = simulate("realistic-model-based", duration=2.0)
    errors = {}
    for tau in (3e-3, 3e-4):
        lagged = simulate(load_scenario(EXAMPLE / "realistic-model-based-lag.toml",
                                        {"plant.time_constant": tau}), duration=2.0)
        assert lagged.status == 0
        errors[tau] = max(np.abs(lagged[k] - base[k]).max() / np.abs(base[k]).max()
                          for k in ("e_roll", "e_pitch", "e_yaw", "e_x", "e_y", "e_z"))
    assert errors[3e-4] < 0.3 * errors[3e-3]        # it converges as the lag vanishes
    assert errors[3e-4] < 0.05


def test_the_plant_s_keys_are_fields_and_bad_ones_are_refused():
    sc = load_scenario(EXAMPLE / "realistic-model-based-lag.toml")
    assert sc.plant_model.endswith("motor_lag.py:MotorLag")
    assert sc.plant_table.time_constant == 0.005
    with pytest.raises(ConfigError, match="did you mean 'plant.time_constant'"):
        load_scenario(EXAMPLE / "realistic-model-based-lag.toml", {"plant.time_constnt": 1.0})
    with pytest.raises(ConfigError, match="plant"):
        load_scenario("paper-pd", {"plant.model": "flapping-nonsense"})


def test_a_plant_update_with_the_wrong_arguments_is_refused(tmp_path):
    (tmp_path / "bad.py").write_text(
        "from fwmav.components import Plant, compiled\n"
        "from fwmav.schema import Table\n\n\n"
        "@compiled\ndef law(t, x, trig):\n    return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)\n\n\n"
        "class Bad(Plant):\n    Table = Table\n    update = law\n")
    with pytest.raises(ConfigError, match=r"Bad.law must take \(t, x, trig, u\)"):
        load_scenario("paper-pd", {"plant.model": f"{tmp_path / 'bad.py'}:Bad"})
