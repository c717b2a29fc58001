"""Scenarios as data: the TOML schema, its validation and the :class:`Scenario` record.

A scenario fixes everything of a run except the vehicle: the attitude and
position controllers with their gains, references, disturbances, initial
conditions and horizon. The paper's four simulations (Sec. V) are shipped as
``paper-pd``, ``paper-model-based``, ``paper-nn-full-state`` and
``paper-nn-output-feedback``; any scenario runs on any vehicle.
"""
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..closed_loop.layout import KIND_NAMES
from ..config import (as_float, as_spd_matrix, as_vector, read_toml, require,
                      resolve_data_file)
from ..errors import ConfigError
from .realism import (Actuators, DisturbanceExtras, ModelError, Sensors, actuators_from,
                      disturbance_extras_from, model_error_from, sample_rate_from, sensors_from)

DATA_DIR = Path(__file__).parent / "data"

ATTITUDE_GAINS = {"pd": ("Kp", "Kd"),
                  "model-based": ("K1", "K2", "observer_gain"),
                  "nn-full-state": ("K1", "K2", "observer_gain"),
                  "nn-output-feedback": ("K1", "K2", "observer_gain")}
POSITION_GAINS = ("K3", "K4", "observer_gain")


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
        lo, hi = self.centre_range
        line = np.linspace(lo, hi, self.nodes) if self.nodes > 1 else np.array([0.5 * (lo + hi)])
        return np.repeat(line[:, None], 12, axis=1)


@dataclass(frozen=True)
class Scenario:
    """One simulation, independent of the vehicle.

    Attributes
    ----------
    name, description : str
    duration, output_step : float
        Horizon and sampling interval of the recorded signals, s.
    rtol : float
        Default relative tolerance of the integrator.
    attitude_controller : str
        ``pd``, ``model-based``, ``nn-full-state`` or ``nn-output-feedback``.
    attitude_gains, position_gains : mapping of str to (3, 3) arrays
        Symmetric positive-definite gains (see ``ATTITUDE_GAINS``, ``POSITION_GAINS``).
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
    sample_rate : float or None
        Sampled-data controller rate (Hz); None for the paper's continuous-time loop.
    sensors, actuators, model_error, disturbance_extras
        The realism options of :mod:`fwmav.scenarios.realism`, "off" by default.
    overrides : tuple of (str, value)
        The fields set on the file by dotted name (``--param``, a sweep), in order.
    """
    name: str
    description: str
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
    sensors: Sensors = field(default_factory=Sensors)
    actuators: Actuators = field(default_factory=Actuators)
    model_error: ModelError = field(default_factory=ModelError)
    disturbance_extras: DisturbanceExtras = field(default_factory=DisturbanceExtras)
    overrides: tuple = ()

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
    def kind(self):
        """Integer code of the attitude controller (see :mod:`fwmav.closed_loop.layout`)."""
        return KIND_NAMES.index(self.attitude_controller)


def _short(value):
    """A compact text of a TOML value for labels (``1e+04``, ``[0.9, 1, 1.1]``)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


#: Optional gains with their defaults: the weight ``P`` of ``−P e_1`` in (18), (24), (46),
#: (73); the paper's laws have ``P = I`` (see fwmav.controllers.model_based).
OPTIONAL_GAINS = {"e1_weight": 1.0}


def _gains(table, names, where, optional=()):
    out = {}
    for n in names:
        out[n] = as_spd_matrix(require(table, n, where), f"{where} {n}")
    for n in optional:
        out[n] = as_spd_matrix(table.get(n, OPTIONAL_GAINS[n]), f"{where} {n}")
    return MappingProxyType(out)


def _sinusoids(data, section, source):
    table = np.zeros((4, 6))
    for j, (loop, cols) in enumerate((("attitude", slice(0, 3)), ("position", slice(3, 6)))):
        sub = data.get(section, {}).get(loop, {})
        where = f"{source} [{section}.{loop}]"
        for i, key in enumerate(("amplitude", "frequency", "phase", "offset")):
            table[i, cols] = as_vector(sub.get(key, 0.0), f"{where} {key}")
    return table


def scenario_from_dict(data, source="scenario"):
    """Build and validate a :class:`Scenario` from parsed TOML."""
    meta = require(data, "scenario", source)
    att = require(data, "attitude", source)
    pos = require(data, "position", source)
    kind = require(att, "controller", f"{source} [attitude]")
    if kind not in ATTITUDE_GAINS:
        raise ConfigError(f"{source} [attitude] controller must be one of "
                          f"{', '.join(ATTITUDE_GAINS)}; got {kind!r}")
    if pos.get("controller", "model-based") != "model-based":
        raise ConfigError(f"{source} [position] controller must be 'model-based'")
    network = None
    if kind.startswith("nn-"):
        net = att.get("network", {})
        where = f"{source} [attitude.network]"
        nodes = net.get("nodes", 16)
        if not isinstance(nodes, int) or nodes < 1:
            raise ConfigError(f"{where} nodes must be a positive integer, got {nodes!r}")
        lo, hi = (as_float(v, f"{where} centre_range") for v in net.get("centre_range", [-1.0, 1.0]))
        if not lo < hi:
            raise ConfigError(f"{where} centre_range must be increasing")
        gamma = as_vector(net.get("gamma", 100.0), f"{where} gamma")
        sigma = as_vector(net.get("sigma", 0.02), f"{where} sigma")
        if np.any(gamma <= 0) or np.any(sigma <= 0):
            raise ConfigError(f"{where} gamma and sigma must be positive")
        network = Network(nodes, (lo, hi), as_float(net.get("width", 2.0), f"{where} width",
                                                    positive=True), gamma, sigma)
    nominal = att.get("nominal_model", {})
    where = f"{source} [attitude.nominal_model]"
    nominal_inertia = nominal.get("inertia", "principal")
    if isinstance(nominal_inertia, str):
        if nominal_inertia not in ("principal", "true"):
            raise ConfigError(f"{where} inertia must be 'principal', 'true' or a 3x3 matrix")
    else:
        nominal_inertia = as_spd_matrix(nominal_inertia, f"{where} inertia")
    hgo = att.get("high_gain_observer", {})
    where = f"{source} [attitude.high_gain_observer]"
    eps = hgo.get("epsilon", "auto")
    if eps != "auto":
        eps = as_float(eps, f"{where} epsilon", positive=True)
    init = data.get("initial", {})
    initial = np.concatenate([as_vector(init.get(k, 0.0), f"{source} [initial] {k}")
                              for k in ("attitude", "attitude_rate", "position", "velocity")])
    duration = as_float(meta.get("duration", 20.0), f"{source} duration", positive=True)
    step = as_float(meta.get("output_step", 0.01), f"{source} output_step", positive=True)
    if step > duration:
        raise ConfigError(f"{source} output_step must not exceed duration")
    sample_rate = sample_rate_from(data, source)
    if sample_rate is not None:
        per_output = step * sample_rate
        if per_output < 1 - 1e-9 or abs(per_output - round(per_output)) > 1e-6:
            raise ConfigError(f"{source} output_step ({step:g} s) must be a whole number of "
                              f"controller sample periods (1/{sample_rate:g} s)")
    return Scenario(
        name=str(meta.get("name", Path(str(source)).stem)),
        description=str(meta.get("description", "")),
        duration=duration, output_step=step,
        rtol=as_float(meta.get("rtol", 1e-8), f"{source} rtol", positive=True),
        attitude_controller=kind,
        attitude_gains=_gains(att, ATTITUDE_GAINS[kind], f"{source} [attitude]",
                              () if kind == "pd" else ("e1_weight",)),
        position_gains=_gains(pos, POSITION_GAINS, f"{source} [position]", ("e1_weight",)),
        network=network,
        nominal_inertia=nominal_inertia,
        nominal_inertia_scale=as_float(nominal.get("inertia_scale", 1.0),
                                       f"{source} [attitude.nominal_model] inertia_scale",
                                       positive=True),
        hgo_epsilon=eps,
        hgo_lambda=as_float(hgo.get("lambda", 2.0), f"{where} lambda", positive=True),
        reference=_sinusoids(data, "reference", source),
        disturbance=_sinusoids(data, "disturbance", source),
        initial=initial,
        pitch_limit=np.deg2rad(as_float(meta.get("pitch_limit_deg", 85.0),
                                        f"{source} pitch_limit_deg", positive=True)),
        sample_rate=sample_rate,
        sensors=sensors_from(data, source, sample_rate),
        actuators=actuators_from(data, source),
        model_error=model_error_from(data, source),
        disturbance_extras=disturbance_extras_from(data, source),
    )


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


def scenario_fields(controller):
    """Every dotted field name a scenario with this attitude controller understands."""
    loops = ("attitude", "position")
    fields = {f"scenario.{k}" for k in ("name", "description", "duration", "output_step",
                                         "rtol", "pitch_limit_deg")}
    fields |= {"attitude.controller", "position.controller"}
    fields |= {f"attitude.{g}" for g in ATTITUDE_GAINS.get(controller, ())}
    fields |= {f"position.{g}" for g in POSITION_GAINS} | {"position.e1_weight"}
    if controller != "pd":
        fields.add("attitude.e1_weight")
    if str(controller).startswith("nn-"):
        fields |= {f"attitude.network.{k}" for k in ("nodes", "centre_range", "width", "gamma",
                                                      "sigma")}
        fields |= {"attitude.nominal_model.inertia", "attitude.nominal_model.inertia_scale"}
    if controller == "nn-output-feedback":
        fields |= {"attitude.high_gain_observer.epsilon", "attitude.high_gain_observer.lambda"}
    for loop in loops:
        fields |= {f"reference.{loop}.{k}" for k in ("amplitude", "frequency", "phase", "offset")}
        fields |= {f"disturbance.{loop}.{k}" for k in ("amplitude", "frequency", "phase",
                                                        "offset")}
        fields |= {f"disturbance.{loop}.step.{k}" for k in ("time", "size")}
        fields |= {f"disturbance.{loop}.gust.{k}" for k in ("std", "band", "components", "seed")}
    fields |= {f"initial.{k}" for k in ("attitude", "attitude_rate", "position", "velocity")}
    fields |= {"control.sample_rate"}
    fields |= {f"sensors.{k}" for k in ("attitude_noise", "rate_noise", "position_noise",
                                         "velocity_noise", "delay", "seed")}
    fields |= {f"actuators.{k}_{w}" for k in ("torque", "force")
               for w in ("limit", "dead_zone", "lag")}
    fields |= {f"model_error.{k}" for k in ("inertia_scale", "products_of_inertia",
                                             "mass_scale")}
    return fields


def load_scenario(name_or_path, overrides=None):
    """Load a shipped scenario by name (e.g. ``"paper-model-based"``) or a TOML file by path.

    ``overrides`` (optional) sets fields by dotted name before validation; see
    :func:`apply_overrides`.
    """
    path = resolve_data_file(name_or_path, DATA_DIR, "scenario")
    data = read_toml(path)
    if overrides:
        data = apply_overrides(data, overrides)
        controller = data.get("attitude", {}).get("controller")
        unknown = sorted(set(map(str, overrides)) - scenario_fields(controller))
        if unknown:
            raise ConfigError(f"{path}: no field {', '.join(map(repr, unknown))} for a "
                              f"{controller} scenario (a misspelt name would change nothing)")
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
