"""The scenario and vehicle of each episode, and the run of its loop with an agent in it.

An episode's scenario is the base scenario file with, in this order, the task's fields
(hover: no reference, at rest), the caller's ``overrides`` and the fields drawn for the
episode. That scenario, with its own controllers, is what a baseline policy reads
(:mod:`fwmav.envs.baseline`); the loop that is flown has its two controllers replaced by
the external ones (:mod:`fwmav.controllers.external`), holding the hover command until the
first action, and on the flapping plants takes the kinematic or drive commands directly
(``[plant] commands = "kinematics"``).
"""
import numpy as np

from ..config import read_toml, resolve_data_file
from ..controllers import external
from ..errors import ConfigError
from ..scenarios.model import DATA_DIR, apply_overrides, load_scenario, scenario_from_dict
from ..vehicle.model import DATA_DIR as VEHICLE_DIR
from ..vehicle.model import Vehicle, vehicle_from_dict
from .randomize import distributions, draw_fields

FLAPPING_PLANTS = ("flapping", "flapping-averaged")
#: The ``[plant] model`` of the scenarios each plant of an environment flies (the rigid body:
#: any other).
PLANT_MODELS = {"flapping": FLAPPING_PLANTS, "flapping-motor": ("flapping-motor",)}


class EpisodeSource:
    """Builds the episodes of a task on a plant (see the module docstring)."""

    def __init__(self, task, plant, scenario, vehicle, overrides, randomize):
        self.path = resolve_data_file(task.scenarios[plant] if scenario is None else scenario,
                                      DATA_DIR, "scenario")
        self.data = read_toml(self.path)
        if overrides is not None and not isinstance(overrides, dict):
            raise ConfigError(f"overrides must map dotted field names to values, got "
                              f"{type(overrides).__name__}")
        self.overrides = {**task.overrides, **(overrides or {})}
        self.base = load_scenario(self.path, self.overrides)
        base = self.base
        if base.sample_rate is None:
            raise ConfigError(f"{self.path}: an environment steps a sampled-data loop: set "
                              f"[control] sample_rate (or pass overrides="
                              f"{{'control.sample_rate': ...}})")
        kind = next((k for k, models in PLANT_MODELS.items() if base.plant_model in models),
                    "rigid")
        if kind != plant:
            wanted = (" or ".join(PLANT_MODELS[plant]) if plant in PLANT_MODELS
                      else "not a flapping one")
            raise ConfigError(f"{self.path}: plant={plant!r} needs a scenario whose [plant] "
                              f"model is {wanted}, got {base.plant_model!r}")
        self.flapping = kind != "rigid"
        self.vehicle_data = self.vehicle_path = None
        if isinstance(vehicle, Vehicle):
            self.nominal = vehicle
        else:
            self.vehicle_path = resolve_data_file(base.vehicle if vehicle is None else vehicle,
                                                  VEHICLE_DIR, "vehicle")
            self.vehicle_data = read_toml(self.vehicle_path)
            self.nominal = vehicle_from_dict(self.vehicle_data, source=str(self.vehicle_path))
        self.parameters = distributions(randomize, self.path, task.randomize)
        if self.vehicle_data is None and any(n.startswith("vehicle.") for n in self.parameters):
            raise ConfigError("randomising vehicle.* fields needs the vehicle as a name or a "
                              "path to its file, not a Vehicle object")
        self.hover = self._hover_command()

    def _hover_command(self):
        """The six commands of the nominal hover, as the external controllers hold them."""
        v = self.nominal
        if not self.flapping:
            return np.array([0.0, 0.0, 0.0, 0.0, 0.0, -v.mass * v.gravity])
        if self.base.plant_model == "flapping-motor":
            from ..vehicle.flapping.motor_allocation import identify_motor
            voltage = identify_motor(v, self.base.plant_table.voltage_limit).hover_voltage
            return np.array([voltage, 0.0, 0.0, 0.0, 0.0, 0.0])
        from ..vehicle.flapping.allocation import identify
        return np.array([identify(v).hover_amplitude, 0.0, 0.0, 0.0, 0.0, 0.0])

    def draw(self, rng):
        """The next episode: ``(scenario, vehicle, run, drawn fields)``; the scenario is the
        one with its own controllers, the run the loop with the external ones."""
        from ..closed_loop.build import build_run
        fields, vehicle_fields = draw_fields(self.parameters, rng)
        data = apply_overrides(self.data, {**self.overrides, **fields})
        scenario = scenario_from_dict(data, source=str(self.path))
        vehicle = self.nominal
        if vehicle_fields:
            vehicle = vehicle_from_dict(apply_overrides(self.vehicle_data, vehicle_fields),
                                        source=str(self.vehicle_path))
        flown = dict(data)
        flown["attitude"] = {"controller": external.ATTITUDE,
                             "command": self.hover[0:3].tolist()}
        flown["position"] = {"controller": external.POSITION,
                             "command": self.hover[3:6].tolist()}
        if self.flapping:
            flown["plant"] = {**data.get("plant", {}), "commands": "kinematics"}
        run = build_run(scenario_from_dict(flown, source=str(self.path)), vehicle)
        return scenario, vehicle, run, {**fields, **vehicle_fields}
