"""The realism sections of a scenario: defaults, validation and where they end up."""
import numpy as np
import pytest

from fwmav.closed_loop.layout import P_ACTUATOR, P_INERTIA, P_MASS
from fwmav.components.base import views
from fwmav.vehicle.actuators import FirstOrder
from fwmav.components import Context
from fwmav.config import read_toml
from fwmav.errors import ConfigError
from fwmav.scenarios.model import (DATA_DIR, PAPER_SCENARIOS, apply_overrides, load_scenario)
from fwmav.scenarios.realism import ModelError
from fwmav.simulation import build_run
from fwmav.vehicle.model import load_vehicle


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_paper_scenarios_have_every_realism_option_off(name):
    sc = load_scenario(name)
    assert sc.sample_rate is None and not sc.sensors.active and not sc.actuators.has_lag
    assert np.all(np.isinf(sc.actuators.limit)) and np.all(sc.actuators.dead_zone == 0)
    assert np.all(sc.model_error.inertia_scale == 1) and sc.model_error.mass_scale == 1
    assert np.all(np.isinf(sc.disturbance_extras.step_time))
    assert np.all(sc.disturbance_extras.gust_std == 0)


@pytest.mark.parametrize("overrides, message", [
    ({"sensors.attitude_noise": 1e-3}, "sample_rate"),
    ({"control.sample_rate": 1000.0, "sensors.delay": 0.0015}, "whole number"),
    ({"control.sample_rate": -5.0}, "positive"),
    ({"actuators.torque_dead_zone": -1.0}, "negative"),
    ({"actuators.force_limit": 0.0}, "positive"),
    ({"model_error.products_of_inertia": "no"}, "products_of_inertia"),
    ({"model_error.inertia_scale": [1.0, 0.0, 1.0]}, "positive"),
    ({"disturbance.attitude.gust.std": 1.0, "disturbance.attitude.gust.band": [3.0, 1.0]},
     "band"),
    ({"disturbance.position.gust.std": 1.0, "disturbance.position.gust.components": 0},
     "components"),
])
def test_invalid_realism_settings_are_rejected_with_a_message(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario("paper-pd", overrides)


def test_overrides_set_nested_fields_and_create_sections():
    data = read_toml(DATA_DIR / "paper-pd.toml")
    out = apply_overrides(data, {"attitude.Kp": 3.0, "sensors.seed": 9})
    assert out["attitude"]["Kp"] == 3.0 and out["sensors"]["seed"] == 9
    assert data["attitude"]["Kp"] != 3.0 and "sensors" not in data     # the input is untouched
    with pytest.raises(ConfigError, match="not a section"):
        apply_overrides(data, {"attitude.Kp.x": 1.0})


def test_model_error_scales_principal_moments_and_can_hide_products():
    inertia = np.array([[4.0, -0.1, 0.2], [-0.1, 3.0, 0.05], [0.2, 0.05, 2.0]])
    scaled = ModelError(np.array([1.21, 0.81, 1.0]), True, 1.0).inertia(inertia)
    np.testing.assert_allclose(np.diag(scaled), [4.84, 2.43, 2.0])
    assert np.linalg.eigvalsh(scaled).min() > 0
    hidden = ModelError(np.ones(3), False, 1.0).inertia(inertia)
    np.testing.assert_array_equal(hidden, np.diag(np.diag(inertia)))


def test_model_error_reaches_the_controller_and_not_the_vehicle():
    vehicle = load_vehicle("hummingbird-robot")
    sc = load_scenario("paper-model-based", {"model_error.inertia_scale": 1.5,
                                             "model_error.mass_scale": 0.8})
    run = build_run(sc, vehicle)
    np.testing.assert_array_equal(run.p[P_INERTIA:P_INERTIA + 9], vehicle.inertia.ravel())
    values = sc.attitude_component.values(sc.attitude, Context(sc, vehicle, sc.initial, None))
    np.testing.assert_allclose(values["inertia"], 1.5 * vehicle.inertia)
    position = sc.position_controller, sc.position
    from fwmav.components.registry import load
    mass0 = load(position[0], "position").values(position[1], Context(sc, vehicle, sc.initial, None))["mass"]
    assert run.p[P_MASS] == vehicle.mass and mass0 == pytest.approx(0.8 * vehicle.mass)


def test_actuator_lag_adds_six_states_after_the_controller():
    sc = load_scenario("paper-model-based", {"actuators.torque_lag": 0.01,
                                             "actuators.force_limit": 2.0})
    run = build_run(sc, load_vehicle("unit"))
    end = run.states("actuator.lag").start
    assert run.x0.size == end + 6
    named = views(FirstOrder, run.p, int(run.p[P_ACTUATOR]), run.x0, run.x0, np.empty(6))
    assert named["lag"].base is run.x0 or np.shares_memory(named["lag"], run.x0[end:])
    np.testing.assert_array_equal(named["limit"], [np.inf] * 3 + [2.0] * 3)
    assert np.all(np.abs(run.x0[end + 3:]) <= 2.0) and np.any(run.x0[end:] != 0)
