"""Scenarios as data: the :class:`Scenario` record, built from a validated scenario file.

A scenario fixes everything of a run except the vehicle: the attitude and
position controllers with their gains, references, disturbances, initial
conditions and horizon. The paper's four simulations (Sec. V) are shipped as
``paper-pd``, ``paper-model-based``, ``paper-nn-full-state`` and
``paper-nn-output-feedback``; any scenario runs on any vehicle. The file format is
declared once in :mod:`fwmav.schema.scenario` (docs/file-formats.md).
"""
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..components.registry import BUILT_IN, component_name, is_reference, load
from ..config import file_name, read_toml, resolve_data_file
from ..errors import ConfigError
from ..schema import scenario as schema
from ..schema.base import matrix, vector
from ..schema.fields import (ATTITUDE_CONTROLLERS, nearest_field, scenario_fields,
                             scenario_tables)
from ..schema.messages import validate
from ..schema.tree import is_table, keys
from .components import (DEFAULTS, SLOTS, component_references, has_own_table, scenario_model,
                         set_reference)
from .realism import (Actuators, DisturbanceExtras, ModelError, Sensors, actuators_from,
                      disturbance_extras_from, model_error_from, sensors_from)

DATA_DIR = Path(__file__).parent / "data"


def _gain_names(table):
    return tuple(k for k, f in keys(table).items() if k != "controller" and not is_table(f))


#: The gains of each attitude controller and of the position controller (the value keys of
#: their tables): symmetric positive-definite 3×3 matrices in :attr:`Scenario.attitude_gains`.
ATTITUDE_GAINS = {c: _gain_names(t) for c, t in zip(ATTITUDE_CONTROLLERS, schema.ATTITUDE_TABLES)}
POSITION_GAINS = _gain_names(schema.Position)


@dataclass(frozen=True)
class Network:
    """RBF network of the NN controllers (eqs. 24–26): not specified by the paper."""
    nodes: int
    centre_range: tuple
    width: float
    gamma: np.ndarray
    sigma: np.ndarray

    def centres(self):
        """Centres evenly spaced on the diagonal of the box ``centre_range``¹², shape (nodes, 12)."""
        from ..controllers.rbf_network import rbf_centres
        return rbf_centres(self.nodes, self.centre_range)


@dataclass(frozen=True)
class Scenario:
    """One simulation, independent of the vehicle.

    Attributes
    ----------
    name, description : str
    vehicle : str
        The vehicle it is flown on unless one is named: a shipped name or a path.
    duration, output_step : float
        Horizon and sampling interval of the recorded signals, s.
    rtol : float
        Default relative tolerance of the integrator.
    attitude_controller : str
        ``pd``, ``model-based``, ``nn-full-state``, ``nn-output-feedback`` (the built-ins,
        :data:`fwmav.components.registry.BUILT_IN`) or a resolved reference to a user's
        component (``/abs/path/file.py:Class``, ``module:Class``).
    attitude : fwmav.schema.Table
        The validated ``[attitude]`` table, as the component declares it.
    attitude_gains, position_gains : mapping of str to (3, 3) arrays
        The 3×3 gains of the two tables (see ``ATTITUDE_GAINS``, ``POSITION_GAINS``).
    network : Network or None
        NN controllers only.
    nominal_inertia : str or ndarray
        ``"principal"`` (diagonal of the vehicle's ``I_p``), ``"true"``, or a 3×3 matrix.
    nominal_inertia_scale : float
        Factor applied to the nominal inertia.
    hgo_epsilon : float or "auto"; hgo_lambda : float
        High-gain observer (42)–(43), output feedback only.
    reference, disturbance : ndarray (4, 6)
        Sinusoid tables (amplitude, frequency, phase, offset) for roll … z.
    initial : ndarray (12,)
        Angles, angle rates, position, velocity at t = 0.
    pitch_limit : float
        |pitch| in rad at which the run is stopped (T is singular at π/2).
    position_error_limit : float
        Distance (m) from the position reference at which the run is stopped as lost
        (``inf``: never).
    attitude_error_limit : float
        Norm (rad) of the attitude error beyond which the run has failed (``inf``: never),
        checked on the recorded samples.
    sample_rate : float or None
        Sampled-data controller rate (Hz); None for the paper's continuous-time loop.
    sensors, actuators, model_error, disturbance_extras
        The realism options of :mod:`fwmav.scenarios.realism`, "off" by default
        (``actuators`` None when the scenario names actuators of its own; ``sensors``
        then holds only the delay and seed its sensor model gives).
    overrides : tuple of (str, value)
        The fields set on the file by dotted name (``--param``, a sweep), in order.
    position_controller, disturbance_model, plant_model, actuator_model, sensor_model : str
        The other components, built-in names or resolved references; ``position``,
        ``disturbance_table``, ``plant_table``, ``actuator_table`` and ``sensor_table``
        their validated tables.
    """
    name: str
    description: str
    vehicle: str
    duration: float
    output_step: float
    rtol: float
    attitude_controller: str
    attitude_gains: MappingProxyType
    position_gains: MappingProxyType
    network: Network | None
    nominal_inertia: object
    nominal_inertia_scale: float
    hgo_epsilon: object
    hgo_lambda: float
    reference: np.ndarray
    disturbance: np.ndarray
    initial: np.ndarray
    pitch_limit: float
    sample_rate: float | None = None
    position_error_limit: float = np.inf
    attitude_error_limit: float = np.inf
    sensors: Sensors = field(default_factory=Sensors)
    actuators: Actuators = field(default_factory=Actuators)
    model_error: ModelError = field(default_factory=ModelError)
    disturbance_extras: DisturbanceExtras = field(default_factory=DisturbanceExtras)
    overrides: tuple = ()
    attitude: object = None
    position_controller: str = "model-based"
    position: object = None
    disturbance_model: str = "none"
    disturbance_table: object = None
    plant_model: str = "rigid-body"
    plant_table: object = None
    actuator_model: str = "first-order"
    actuator_table: object = None
    sensor_model: str = "white-noise"
    sensor_table: object = None
    environment: object = None

    @property
    def label(self):
        """The name and the fields set on the file, e.g. ``paper-pd [attitude.Kp=1e4]``.

        Figures and tables tell runs apart by it: two runs of one scenario with
        different ``--param`` values get different labels.
        """
        if not self.overrides:
            return self.name
        return f"{self.name} [{', '.join(f'{k}={_short(v)}' for k, v in self.overrides)}]"

    @property
    def attitude_component(self):
        """The attitude controller's component class (:mod:`fwmav.components`)."""
        return load(self.attitude_controller)

    @property
    def controller_name(self):
        """The attitude controller's name in tables and figures."""
        return component_name(self.attitude_controller)

    @property
    def components(self):
        """The references of the attitude and position controllers, the disturbance model,
        the plant, the actuators and the sensors, in the order of :data:`fwmav.components.registry.KINDS`
        (:func:`fwmav.closed_loop.compose.compose`)."""
        return (self.attitude_controller, self.position_controller, self.disturbance_model,
                self.plant_model, self.actuator_model, self.sensor_model)


def _short(value):
    """A compact text of a TOML value for labels (``1e+04``, ``[0.9, 1, 1.1]``)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _gains(table, names):
    return MappingProxyType({n: matrix(getattr(table, n)) for n in names})


def _sinusoids(table):
    """The (4, 6) table of rows amplitude, frequency, phase, offset for roll … z."""
    return np.array([np.concatenate([vector(getattr(getattr(table, loop), key))
                                     for loop in ("attitude", "position")])
                     for key in ("amplitude", "frequency", "phase", "offset")])


def scenario_from_dict(data, source="scenario"):
    """Validate parsed TOML against the scenario file format (:func:`scenario_model`) and
    build the :class:`Scenario`; :class:`ConfigError` naming ``source``, the table and
    the key. A user's components are loaded here, from their references."""
    refs = component_references(data, source)
    for kind, reference in refs.items():
        path, key = SLOTS[kind]
        where = f"[{'.'.join(path)}] {key}"
        if isinstance(reference, str) and reference not in BUILT_IN[kind] \
                and not is_reference(reference, kind):
            raise ConfigError(f"{source}: {where} must be one of "
                              f"{', '.join(map(repr, BUILT_IN[kind]))}, or a component given "
                              f"as 'file.py:Class' or 'module:Class'; got {reference!r}")
        if is_reference(reference, kind):
            try:
                load(reference, kind)
            except ConfigError as exc:
                raise ConfigError(f"{source}: {where}: {exc}") from None
            data = set_reference(data, path, key, reference)
    model = scenario_model(*(r if has_own_table(r, k) else DEFAULTS.get(k, "pd")
                             for k, r in refs.items()))
    file = validate(model, data, source)
    meta, att, pos = file.scenario, file.attitude, file.position
    network = None
    if isinstance(getattr(att, "network", None), schema.Network):
        net = att.network
        network = Network(net.nodes, tuple(float(c) for c in net.centre_range),
                          float(net.width), vector(net.gamma), vector(net.sigma))
    nominal = getattr(att, "nominal_model", None) or schema.NominalModel()
    component = load(att.controller)
    model_table = file.disturbance.model
    hgo = getattr(att, "high_gain_observer", None) or schema.HighGainObserver()
    rate = file.control.sample_rate
    return Scenario(
        name=file_name(meta.name, source, DATA_DIR),
        description=meta.description, vehicle=meta.vehicle,
        duration=float(meta.duration), output_step=float(meta.output_step),
        rtol=float(meta.rtol),
        attitude_controller=att.controller,
        attitude_gains=_gains(att, [n for n, p in component.parameters.items()
                                    if p.shape == (3, 3) and n in type(att).model_fields]),
        position_gains=_gains(pos, [n for n, p in load(pos.controller, "position")
                                    .parameters.items()
                                    if p.shape == (3, 3) and n in type(pos).model_fields]),
        network=network,
        nominal_inertia=nominal.inertia if isinstance(nominal.inertia, str)
        else matrix(nominal.inertia),
        nominal_inertia_scale=float(nominal.inertia_scale),
        hgo_epsilon=hgo.epsilon if hgo.epsilon == "auto" else float(hgo.epsilon),
        hgo_lambda=float(hgo.lambda_),
        reference=_sinusoids(file.reference),
        disturbance=_sinusoids(file.disturbance),
        initial=np.concatenate([vector(getattr(file.initial, k))
                                for k in ("attitude", "attitude_rate", "position", "velocity")]),
        pitch_limit=np.deg2rad(float(meta.pitch_limit_deg)),
        position_error_limit=(np.inf if meta.position_error_limit is None
                              else float(meta.position_error_limit)),
        attitude_error_limit=(np.inf if meta.attitude_error_limit is None
                              else float(meta.attitude_error_limit)),
        sample_rate=None if rate is None else float(rate),
        sensors=_sensors(file.sensors),
        actuators=(actuators_from(file.actuators)
                   if file.actuators.model in BUILT_IN["actuator"] else None),
        model_error=model_error_from(file.model_error),
        disturbance_extras=disturbance_extras_from(file.disturbance),
        attitude=att,
        position_controller=pos.controller,
        position=pos,
        disturbance_model=model_table.component,
        disturbance_table=model_table,
        plant_model=file.plant.model,
        plant_table=file.plant,
        actuator_model=file.actuators.model,
        actuator_table=file.actuators,
        sensor_model=file.sensors.model,
        sensor_table=file.sensors,
        environment=file.environment,
    )


def _sensors(table):
    """:class:`~fwmav.scenarios.realism.Sensors` of the built-in sensors; for a user's, the
    delay and seed its ``timing`` gives (its noise is its own)."""
    if table.model in BUILT_IN["sensor"]:
        return sensors_from(table)
    from .realism import Sensors
    delay, seed = load(table.model, "sensor").timing(table)
    return Sensors(delay=delay, seed=seed)


def apply_overrides(data, overrides):
    """A copy of parsed TOML ``data`` with ``{"section.sub.key": value}`` entries set.

    Missing sections are created, so any field of the schema can be set, e.g.
    ``{"attitude.K1": 300.0, "control.sample_rate": 1000.0, "sensors.seed": 4}``.
    """
    import copy
    out = copy.deepcopy(data)
    for dotted, value in overrides.items():
        keys = str(dotted).split(".")
        table = out
        for k in keys[:-1]:
            sub = table.setdefault(k, {})
            if not isinstance(sub, dict):
                raise ConfigError(f"cannot set {dotted!r}: {k!r} is a value, not a section")
            table = sub
        table[keys[-1]] = value
    return out


def check_override_names(overrides, data, source):
    """Refuse a name in ``overrides`` that the scenario does not have (it would change
    nothing) or that names a table; the names come from the declaration."""
    slots = {".".join(path + (key,)) for path, key in SLOTS.values()}
    named = apply_overrides(data, {k: v for k, v in overrides.items() if k in slots})
    refs = component_references(named, source)
    for kind, reference in refs.items():
        reference = reference if reference is not None else DEFAULTS.get(kind)
        if reference not in BUILT_IN[kind]:
            if not is_reference(reference, kind):
                return              # validation reports the component itself
            try:
                load(reference, kind)
            except ConfigError:
                return              # ... and a reference that does not load
        refs[kind] = reference
    controller = refs["attitude"]
    others = tuple(refs[kind] for kind in SLOTS if kind != "attitude")
    known, tables = scenario_fields(controller, *others), scenario_tables(controller, *others)
    for name in map(str, overrides):
        if name in tables:
            example = next(k for k in known if k.startswith(name + ".")
                           and not k.endswith(".controller"))
            raise ConfigError(f"{source}: cannot set {name!r}: it is a table, not a value; set "
                              f"its fields, e.g. {example!r}")
        if name not in known:
            others = [c for c in ATTITUDE_CONTROLLERS if name in scenario_fields(c)]
            hint = (f": it is a field of {', '.join(others)}" if others else
                    f" (a misspelt name would change nothing){nearest_field(name, known)}")
            raise ConfigError(f"{source}: no field {name!r} for a {controller} scenario{hint}")


def load_scenario(name_or_path, overrides=None):
    """Load a shipped scenario by name (e.g. ``"paper-model-based"``) or a TOML file by path.

    ``overrides`` (optional) sets fields by dotted name before validation; see
    :func:`apply_overrides`. A name the scenario does not have is refused.
    """
    path = resolve_data_file(name_or_path, DATA_DIR, "scenario")
    data = read_toml(path)
    if overrides is not None and not isinstance(overrides, Mapping):
        raise ConfigError(f"overrides must map dotted field names to values, e.g. "
                          f"{{'attitude.K1': 300.0}}; got {type(overrides).__name__}")
    if overrides:
        check_override_names(overrides, data, path)
        data = apply_overrides(data, overrides)
    scenario = scenario_from_dict(data, source=str(path))
    if overrides:
        from dataclasses import replace
        scenario = replace(scenario, overrides=tuple((str(k), v) for k, v in overrides.items()))
    return scenario


def shipped_scenarios():
    """Names of the scenarios shipped with fwmav."""
    return sorted(p.stem for p in DATA_DIR.glob("*.toml"))


PAPER_SCENARIOS = ("paper-pd", "paper-model-based", "paper-nn-full-state",
                   "paper-nn-output-feedback")
#: The same four controllers in a realistic loop on the hummingbird robot
#: (docs/realistic-results.md).
REALISTIC_SCENARIOS = tuple(n.replace("paper-", "realistic-") for n in PAPER_SCENARIOS)
SCENARIO_SETS = {"paper": PAPER_SCENARIOS, "realistic": REALISTIC_SCENARIOS}
