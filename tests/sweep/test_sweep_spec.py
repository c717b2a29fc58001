"""Sweep specifications: the runs they list, reproducibly, and the mistakes they refuse."""
import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.sweep.spec import load_spec, spec_from_dict


def spec(parameters, **sweep):
    return spec_from_dict({"sweep": {"scenarios": ["paper-pd"], **sweep},
                           "parameters": parameters})


def test_grid_lists_the_cartesian_product_for_each_scenario():
    s = spec({"attitude.Kp": {"values": [1.0, 2.0, 3.0]}, "sensors.seed": {"values": [0, 1]}},
             scenarios=["paper-pd", "paper-model-based"])
    runs = s.runs()
    assert len(runs) == 2 * 3 * 2 and [r.run_id for r in runs] == list(range(12))
    points = {(r.overrides["attitude.Kp"], r.overrides["sensors.seed"]) for r in runs[:6]}
    assert points == {(k, seed) for k in (1.0, 2.0, 3.0) for seed in (0, 1)}
    assert {r.scenario for r in runs[6:]} == {"paper-model-based"}


def test_random_sample_is_reproducible_from_its_seed_and_respects_bounds():
    params = {"model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3},
              "attitude.Kp": {"loguniform": [1.0, 100.0]},
              "sensors.seed": {"integers": [0, 10]},
              "model_error.mass_scale": {"normal": [1.0, 0.01]},
              "model_error.products_of_inertia": {"values": [True, False]}}
    a = spec(params, mode="random", samples=200, seed=3).runs()
    b = spec(params, mode="random", samples=200, seed=3).runs()
    c = spec(params, mode="random", samples=200, seed=4).runs()
    assert [r.overrides for r in a] == [r.overrides for r in b]
    assert [r.overrides for r in a] != [r.overrides for r in c]
    scale = np.array([r.overrides["model_error.inertia_scale"] for r in a])
    assert scale.shape == (200, 3) and scale.min() >= 0.8 and scale.max() <= 1.2
    kp = np.array([r.overrides["attitude.Kp"] for r in a])
    assert kp.min() >= 1.0 and kp.max() <= 100.0 and np.median(kp) < 30   # log-uniform
    seeds = {r.overrides["sensors.seed"] for r in a}
    assert seeds <= set(range(10)) and all(isinstance(x, int) for x in seeds)
    assert {r.overrides["model_error.products_of_inertia"] for r in a} == {True, False}


def test_fingerprint_changes_with_what_defines_the_runs():
    base = spec({"attitude.Kp": {"values": [1.0, 2.0]}})
    assert base.fingerprint() == spec({"attitude.Kp": {"values": [1.0, 2.0]}}).fingerprint()
    assert base.fingerprint() != spec({"attitude.Kp": {"values": [1.0, 3.0]}}).fingerprint()
    assert base.fingerprint() != spec({"attitude.Kp": {"values": [1.0, 2.0]}},
                                      duration=1.0).fingerprint()


@pytest.mark.parametrize("parameters, sweep, message", [
    ({"attitude.Kp": {"uniform": [1.0, 2.0]}}, {}, "grid sweep needs"),
    ({"attitude.Kp": {"gamma": [1.0, 2.0]}}, {"mode": "random"}, "unknown key 'gamma'"),
    ({"attitude.Kp": {"uniform": [1.0, 2.0], "normal": [1.0, 0.1]}}, {"mode": "random"},
     "exactly one of"),
    ({"attitude.Kp": {"uniform": [2.0, 1.0]}}, {"mode": "random"}, "low < high"),
    ({"attitude.Kp": {"loguniform": [0.0, 1.0]}}, {"mode": "random"}, "0 < low"),
    ({"attitude.Kp": {"values": []}}, {}, "at least 1 item"),
    ({"attitude.Kp": 3.0}, {}, "must be a table"),
    ({}, {"mode": "latin"}, "mode must be"),
    ({}, {"mode": "random", "samples": 0}, "samples"),
])
def test_malformed_specs_are_refused_with_a_message(parameters, sweep, message):
    with pytest.raises(ConfigError, match=message):
        spec(parameters, **sweep)


def test_a_field_the_scenario_would_ignore_is_refused_before_running(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\n[parameters."attitude.K1"]\n'
                    'values = [1.0]\n')
    with pytest.raises(ConfigError, match="attitude.K1"):
        load_spec(path)
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\n[parameters."attitude.Kp"]\n'
                    'values = [1.0]\n[parameters."vehicle.mass"]\nvalues = [1.0]\n')
    assert len(load_spec(path).runs()) == 1


@pytest.mark.parametrize("body, message", [
    ('mode = "random"\nsamples = 1000000000\n[parameters."sensors.seed"]\nintegers = [0, 9]\n',
     "more than the 1,000,000 a sweep may list"),
    ('mode = "grid"\n' + "".join(f'[parameters."{f}"]\nvalues = [{", ".join(["1.0"] * 300)}]\n'
                                 for f in ("attitude.Kp", "attitude.Kd", "position.K3",
                                           "position.K4")), "more than the 1,000,000"),
    ('mode = "random"\nsamples = 2\n[parameters."model_error.inertia_scale"]\n'
     'uniform = [0.9, 1.1]\nsize = 1000000000\n', "size must be at most 9"),
    ('rtol = 2.0\n', r"rtol must be less than 1"),
])
def test_a_sweep_too_large_to_list_or_with_a_bad_tolerance_is_refused_at_load_time(
        tmp_path, body, message):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\n' + body)
    with pytest.raises(ConfigError, match=message):
        load_spec(path)


def test_without_a_vehicle_each_scenario_runs_on_its_own(tmp_path):
    spec = spec_from_dict({"sweep": {"scenarios": ["paper-pd", "flapping-hover"]}})
    assert [r.vehicle for r in spec.runs()] == ["hummingbird-robot", "flapping-hummingbird"]
    named = spec_from_dict({"sweep": {"scenarios": ["paper-pd", "flapping-hover"],
                                      "vehicle": "unit"}})
    assert [r.vehicle for r in named.runs()] == ["unit", "unit"]


def test_a_scenario_that_cannot_fly_its_vehicle_is_refused_before_any_run(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nscenarios = ["flapping-hover"]\nvehicle = "hummingbird-robot"\n')
    with pytest.raises(ConfigError, match="flapping-hover on hummingbird-robot: .*no "
                                          "\\[vehicle.flapping\\] table"):
        load_spec(path)
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\nduration = 0.001\n')
    with pytest.raises(ConfigError, match="paper-pd on hummingbird-robot: duration 0.001 s is "
                                          "shorter than the output step"):
        load_spec(path)
