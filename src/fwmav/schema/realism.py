"""The realism tables of a scenario file, each "off" by default (see
:mod:`fwmav.scenarios.realism` for what they do).

Numbers may be scalars (all three axes) or lists of three.
"""
from typing import Annotated, Literal, Optional

from annotated_types import Le
from pydantic import Field, field_validator, model_validator

from .base import Count, NonNegative, NonNegativeVector, Positive, PositiveVector, Seed, Table
from .base import Interval, Vector


class Control(Table):
    """``[control]``: the controller's sampling."""
    sample_rate: Optional[Positive] = Field(
        None, description="Hz: sampled-data controller with zero-order hold; "
                          "none: the paper's continuous-time loop")


class Sensors(Table):
    """``[sensors]``: white measurement noise and delay; they need ``[control] sample_rate``.
    ``model = "file.py:Class"`` names other sensors (docs/extending.md), the other keys then
    its own."""
    model: Literal["white-noise"] = Field("white-noise", description="the sensors: "
                                                                   "white-noise, or a "
                                                                   "reference 'file.py:Class'")
    attitude_noise: NonNegativeVector = Field(
        0.0, description="rad, standard deviation of the measured Euler angles")
    rate_noise: NonNegativeVector = Field(
        0.0, description="rad/s, standard deviation of the measured angle rates")
    position_noise: NonNegativeVector = Field(
        0.0, description="m, standard deviation of the measured position")
    velocity_noise: NonNegativeVector = Field(
        0.0, description="m/s, standard deviation of the measured velocity")
    delay: NonNegative = Field(
        0.0, description="s, measurement delay, a whole number of sample periods")
    seed: Seed = Field(0, description="seed of the noise")
    average: bool = Field(
        False, description="measure the mean of the state over the sample period before "
                           "each sample (integrate and dump) instead of its value")
    average_periods: Annotated[Count, Le(64)] = Field(
        1, description="with average: the mean over the last N sample periods, a sliding "
                       "window (at a sample rate N f, a whole wingbeat)")

    @model_validator(mode="after")
    def _average_or_delay(self):
        if self.average and self.delay > 0:
            raise ValueError("average and a delay together are not supported")
        if self.average_periods > 1 and not self.average:
            raise ValueError("average_periods needs average = true")
        return self


class Actuators(Table):
    """``[actuators]``: per axis (roll, pitch, yaw torques; x, y, z body forces): dead zone,
    saturation and first-order lag; ``model = "file.py:Class"`` names other actuators
    (docs/extending.md), the other keys then its own."""
    model: Literal["first-order"] = Field("first-order", description="the actuators: "
                                                                   "first-order, or a "
                                                                   "reference 'file.py:Class'")
    torque_limit: Optional[PositiveVector] = Field(
        None, description="N m, saturation of the torques; none: no limit")
    force_limit: Optional[PositiveVector] = Field(
        None, description="N, saturation of the forces; none: no limit")
    torque_dead_zone: NonNegativeVector = Field(0.0, description="N m, half-width")
    force_dead_zone: NonNegativeVector = Field(0.0, description="N, half-width")
    torque_lag: NonNegativeVector = Field(
        0.0, description="s, first-order time constant of the torques")
    force_lag: NonNegativeVector = Field(
        0.0, description="s, first-order time constant of the forces")


class ModelError(Table):
    """``[model_error]``: how the controllers' model of the vehicle differs from the vehicle."""
    inertia_scale: PositiveVector = Field(
        1.0, description="factor on each principal moment of I_p (S^1/2 I_p S^1/2)")
    products_of_inertia: bool = Field(
        True, description="whether the controllers know the products of inertia")
    mass_scale: Positive = Field(1.0, description="factor on the mass m")


class Step(Table):
    """``[disturbance.<loop>.step]``: a step added to the sinusoid."""
    time: NonNegativeVector = Field(0.0, description="s, when the step starts")
    size: Vector = Field(0.0, description="N m (attitude) or N (position)")


class Gust(Table):
    """``[disturbance.<loop>.gust]``: band-limited random gusts (a sum of sinusoids).

    ``band``, ``components`` and ``seed`` are shared by both loops: a position gust table
    sets the band, and its components and seed where it gives them, over the attitude one.
    """
    std: NonNegativeVector = Field(
        0.0, description="N m (attitude) or N (position), standard deviation")
    band: Interval = Field([0.0, 1.0], description="Hz, [low, high] with 0 <= low < high")
    components: Count = Field(16, description="number of sinusoids")
    seed: Seed = Field(0, description="seed of the random phases and frequencies")

    @field_validator("band")
    @classmethod
    def _band_from_zero(cls, band):
        if band[0] < 0:
            raise ValueError("must be [low, high] Hz with 0 <= low < high")
        return band
