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

Numbers may be scalars (all three axes) or lists of three. The tables are declared in
:mod:`fwmav.schema.realism` (every field with its unit: docs/file-formats.md); the
functions here turn the validated tables into the records below.
"""
from dataclasses import dataclass, field

import numpy as np

from ..schema.base import vector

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


NOISES = ("attitude_noise", "rate_noise", "position_noise", "velocity_noise")


def sensors_from(table):
    """:class:`Sensors` from a validated ``[sensors]`` table (:mod:`fwmav.schema.realism`)."""
    std = np.concatenate([vector(getattr(table, k)) for k in NOISES])
    return Sensors(std, float(table.delay), table.seed)


def actuators_from(table):
    """:class:`Actuators` from a validated ``[actuators]`` table; no limit is ``inf``."""
    limit = np.concatenate([np.full(3, np.inf) if v is None else vector(v)
                            for v in (table.torque_limit, table.force_limit)])
    dead = np.concatenate([vector(table.torque_dead_zone), vector(table.force_dead_zone)])
    lag = np.concatenate([vector(table.torque_lag), vector(table.force_lag)])
    return Actuators(limit, dead, lag)


def model_error_from(table):
    """:class:`ModelError` from a validated ``[model_error]`` table."""
    return ModelError(vector(table.inertia_scale), table.products_of_inertia,
                      float(table.mass_scale))


def disturbance_extras_from(table):
    """:class:`DisturbanceExtras` from a validated ``[disturbance]`` table.

    A loop without a step table has no step (``inf``). The gusts' band, components and
    seed are shared by the loops: the position loop's gust table overrides those of the
    attitude loop (its band always; components and seed where it gives them).
    """
    out = DisturbanceExtras()
    step_time, step_size = out.step_time.copy(), out.step_size.copy()
    gust_std = out.gust_std.copy()
    band, components, seed = out.gust_band, out.gust_components, out.gust_seed
    for loop, cols in LOOPS:
        sec = getattr(table, loop)
        if sec.step is not None:
            step_time[cols] = vector(sec.step.time)
            step_size[cols] = vector(sec.step.size)
        if sec.gust is not None:
            gust_std[cols] = vector(sec.gust.std)
            band = tuple(float(b) for b in sec.gust.band)
            given = sec.gust.model_fields_set          # unset: kept from the attitude loop
            components = sec.gust.components if "components" in given else components
            seed = sec.gust.seed if "seed" in given else seed
    return DisturbanceExtras(step_time, step_size, gust_std, band, components, seed)
