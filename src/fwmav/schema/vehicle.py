"""The vehicle file: one ``[vehicle]`` table of rigid-body parameters (paper Sec. II)."""
from typing import Optional

from pydantic import Field, model_validator

from .base import Matrix, NonNegative, Positive, Table, matrix, spd_problem
from .flapping import Flapping, totals_problem


class Wing(Table):
    """``[vehicle.wing]``: kept for aerodynamic models; unused by the rigid-body model (the
    flapping-wing model reads ``[vehicle.flapping.wing]``)."""
    length: Optional[Positive] = Field(None, description="m, wing length")
    mean_chord: Optional[Positive] = Field(None, description="m, mean chord")
    wingbeat_frequency: Optional[Positive] = Field(None, description="Hz")


class VehicleTable(Table):
    """``[vehicle]``: mass and inertia of the rigid body."""
    name: Optional[str] = Field(None, description="identifier; none, or a shipped vehicle's "
                                                  "name in a copy of its file: the file name "
                                                  "without .toml")
    description: str = Field("", description="where the numbers come from")
    mass: Positive = Field(description="kg, mass m, the diagonal of M_t (2)")
    gravity: NonNegative = Field(9.81, description="m/s^2, gravitational acceleration g")
    inertia: Matrix = Field(
        description="inertia tensor I_p about the centre of gravity in body axes, in units of "
                    "inertia_scale kg m^2; symmetric positive definite, products of inertia "
                    "included (1)")
    inertia_scale: Positive = Field(1.0, description="factor on inertia (1e-9: the matrix is "
                                                     "in 1e-9 kg m^2)")
    wing: Wing = Field(default_factory=Wing, description="wing geometry")
    flapping: Optional[Flapping] = Field(None, description="the flapping-wing model; none: "
                                                           "a rigid body only")

    @model_validator(mode="after")
    def _inertia_is_spd(self):
        import numpy as np
        with np.errstate(over="ignore"):
            problem = spd_problem(matrix(self.inertia) * self.inertia_scale)
        if problem:
            raise ValueError(f"inertia {problem}")
        if self.flapping is not None:
            problem = totals_problem(self.flapping, self.mass,
                                     matrix(self.inertia) * self.inertia_scale)
            if problem:
                raise ValueError(problem)
        return self


class VehicleFile(Table):
    """A vehicle file holds one table, ``[vehicle]``; ``load_vehicle`` reads it."""
    vehicle: VehicleTable = Field(description="the rigid body")
