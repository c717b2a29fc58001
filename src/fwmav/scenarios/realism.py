"""Beyond the paper: the realism sections of a scenario, each "off" by default.

=========================  =================================================================
TOML section               meaning
=========================  =================================================================
``[control]``              ``sample_rate`` (Hz): sampled-data controller with zero-order hold
``[sensors]``              white noise (standard deviations ``attitude_noise`` rad,
                           ``rate_noise`` rad/s, ``position_noise`` m, ``velocity_noise``
                           m/s), ``delay`` (s, whole samples), ``seed``; needs a sample rate
``[actuators]``            ``torque_limit``/``force_limit`` (saturation), ``torque_dead_zone``/
                           ``force_dead_zone`` (half-widths), ``torque_lag``/``force_lag``
                           (first-order time constants, s)
``[model_error]``          the controller's model of the vehicle: ``inertia_scale`` per axis,
                           ``products_of_inertia`` (known or not), ``mass_scale``
``[disturbance.<loop>.     a step (``time``, ``size``) and band-limited random gusts
step]``, ``…gust]``        (``std``, ``band`` in Hz, ``components``, ``seed``) per loop
=========================  =================================================================

Numbers may be scalars (all three axes) or lists of three.
"""
from dataclasses import dataclass, field

import numpy as np

from ..config import as_float, as_vector
from ..errors import ConfigError

LOOPS = (("attitude", slice(0, 3)), ("position", slice(3, 6)))


@dataclass(frozen=True)
class Sensors:
    """Measurement noise (standard deviations of angles, rates, position, velocity) and delay."""
    noise_std: np.ndarray = field(default_factory=lambda: np.zeros(12))
    delay: float = 0.0
    seed: int = 0

    @property
    def active(self):
        return bool(np.any(self.noise_std > 0) or self.delay > 0)


@dataclass(frozen=True)
class Actuators:
    """Per input axis (roll, pitch, yaw torques; x, y, z body forces)."""
    limit: np.ndarray = field(default_factory=lambda: np.full(6, np.inf))
    dead_zone: np.ndarray = field(default_factory=lambda: np.zeros(6))
    lag: np.ndarray = field(default_factory=lambda: np.zeros(6))

    @property
    def has_lag(self):
        return bool(np.any(self.lag > 0))


@dataclass(frozen=True)
class ModelError:
    """How the controllers' model of the vehicle differs from the vehicle."""
    inertia_scale: np.ndarray = field(default_factory=lambda: np.ones(3))
    products_of_inertia: bool = True
    mass_scale: float = 1.0

    def inertia(self, true_inertia):
        """``S^½ I S^½`` with ``S = diag(inertia_scale)``; products zeroed if unknown.

        Scaling this way multiplies each principal moment by its factor and keeps the
        matrix positive definite.
        """
        root = np.sqrt(self.inertia_scale)
        model = root[:, None] * true_inertia * root[None, :]
        return model if self.products_of_inertia else np.diag(np.diag(model))


@dataclass(frozen=True)
class DisturbanceExtras:
    """Steps and gusts added to the sinusoidal disturbance of each axis."""
    step_time: np.ndarray = field(default_factory=lambda: np.full(6, np.inf))
    step_size: np.ndarray = field(default_factory=lambda: np.zeros(6))
    gust_std: np.ndarray = field(default_factory=lambda: np.zeros(6))
    gust_band: tuple = (0.0, 1.0)
    gust_components: int = 16
    gust_seed: int = 0


def _vec(table, key, default, where, *, nonnegative=False, positive=False):
    v = as_vector(table.get(key, default), f"{where} {key}")
    if nonnegative and np.any(v < 0):
        raise ConfigError(f"{where} {key} must not be negative")
    if positive and np.any(v <= 0):
        raise ConfigError(f"{where} {key} must be positive")
    return v


def _int(table, key, default, where, minimum):
    v = table.get(key, default)
    if not isinstance(v, int) or isinstance(v, bool) or v < minimum:
        raise ConfigError(f"{where} {key} must be an integer >= {minimum}, got {v!r}")
    return v


def sample_rate_from(data, source):
    """``[control] sample_rate`` in Hz, or None for the paper's continuous-time control."""
    rate = data.get("control", {}).get("sample_rate")
    return None if rate is None else as_float(rate, f"{source} [control] sample_rate",
                                              positive=True)


def sensors_from(data, source, sample_rate):
    sec = data.get("sensors", {})
    where = f"{source} [sensors]"
    std = np.concatenate([_vec(sec, k, 0.0, where, nonnegative=True)
                          for k in ("attitude_noise", "rate_noise", "position_noise",
                                    "velocity_noise")])
    delay = as_float(sec.get("delay", 0.0), f"{where} delay", nonnegative=True)
    sensors = Sensors(std, delay, _int(sec, "seed", 0, where, 0))
    if sensors.active and sample_rate is None:
        raise ConfigError(f"{where} noise and delay need a sampled-data controller: "
                          "set [control] sample_rate")
    if sample_rate is not None and delay > 0:
        samples = delay * sample_rate
        if abs(samples - round(samples)) > 1e-6:
            raise ConfigError(f"{where} delay must be a whole number of sample periods "
                              f"(1/{sample_rate:g} s), got {delay:g} s")
    return sensors


def actuators_from(data, source):
    sec = data.get("actuators", {})
    where = f"{source} [actuators]"
    limit = np.concatenate([_vec(sec, f"{k}_limit", np.inf, where, positive=True)
                            if f"{k}_limit" in sec else np.full(3, np.inf)
                            for k in ("torque", "force")])
    dead = np.concatenate([_vec(sec, f"{k}_dead_zone", 0.0, where, nonnegative=True)
                           for k in ("torque", "force")])
    lag = np.concatenate([_vec(sec, f"{k}_lag", 0.0, where, nonnegative=True)
                          for k in ("torque", "force")])
    return Actuators(limit, dead, lag)


def model_error_from(data, source):
    sec = data.get("model_error", {})
    where = f"{source} [model_error]"
    known = sec.get("products_of_inertia", True)
    if not isinstance(known, bool):
        raise ConfigError(f"{where} products_of_inertia must be true (known) or false")
    return ModelError(_vec(sec, "inertia_scale", 1.0, where, positive=True), known,
                      as_float(sec.get("mass_scale", 1.0), f"{where} mass_scale", positive=True))


def disturbance_extras_from(data, source):
    out = DisturbanceExtras()
    step_time, step_size = out.step_time.copy(), out.step_size.copy()
    gust_std = out.gust_std.copy()
    band, components, seed = out.gust_band, out.gust_components, out.gust_seed
    for loop, cols in LOOPS:
        sec = data.get("disturbance", {}).get(loop, {})
        if "step" in sec:
            where = f"{source} [disturbance.{loop}.step]"
            step_time[cols] = _vec(sec["step"], "time", 0.0, where, nonnegative=True)
            step_size[cols] = _vec(sec["step"], "size", 0.0, where)
        if "gust" in sec:
            g = sec["gust"]
            where = f"{source} [disturbance.{loop}.gust]"
            gust_std[cols] = _vec(g, "std", 0.0, where, nonnegative=True)
            lo, hi = (as_float(v, f"{where} band") for v in g.get("band", [0.0, 1.0]))
            if not 0 <= lo < hi:
                raise ConfigError(f"{where} band must be [low, high] Hz with 0 <= low < high")
            band = (lo, hi)
            components = _int(g, "components", components, where, 1)
            seed = _int(g, "seed", seed, where, 0)
    return DisturbanceExtras(step_time, step_size, gust_std, band, components, seed)
