"""The vehicle record and its TOML loader.

A vehicle is data: a TOML file with a ``[vehicle]`` table. Shipped vehicles live
in ``fwmav/vehicle/data``; ``load_vehicle("unit")`` finds them by name and
``load_vehicle("my.toml")`` reads a user's file. The format is declared once in
:mod:`fwmav.schema.vehicle` (docs/file-formats.md).
"""
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import file_name, read_toml, resolve_data_file
from ..schema.base import matrix
from ..schema.messages import validate
from ..schema.vehicle import VehicleFile

DATA_DIR = Path(__file__).parent / "data"


@dataclass(frozen=True)
class Vehicle:
    """Rigid-body parameters of an FWMAV (paper Sec. II, Table I).

    Attributes
    ----------
    name : str
        Identifier (the file stem for shipped vehicles).
    mass : float
        Mass ``m`` in kg, the diagonal of ``M_t`` (eq. 2).
    gravity : float
        Gravitational acceleration ``g`` in m/s².
    inertia : ndarray, shape (3, 3)
        Inertia tensor ``I_p`` about the centre of gravity in body axes, kg·m²,
        symmetric positive definite, products of inertia included (eq. 1).
    wing : dict
        Wing geometry kept for aerodynamic models (length m, mean chord m,
        wingbeat frequency Hz); not used by the rigid-body model.
    description : str
        Where the numbers come from.
    flapping : fwmav.schema.flapping.Flapping or None
        The validated ``[vehicle.flapping]`` table (the flapping-wing model,
        :mod:`fwmav.vehicle.flapping`), or None for a rigid body only. ``mass`` and
        ``inertia`` stay the rigid-body totals.
    """

    name: str
    mass: float
    gravity: float
    inertia: np.ndarray
    wing: dict = field(default_factory=dict)
    description: str = ""
    flapping: object = None

    def __post_init__(self):
        self.inertia.setflags(write=False)


def vehicle_from_dict(data, source="vehicle"):
    """Validate parsed TOML against :class:`fwmav.schema.vehicle.VehicleFile` and build the
    :class:`Vehicle`; :class:`ConfigError` naming ``source``, the table and the key."""
    table = validate(VehicleFile, data, source).vehicle
    wing = {k: float(v) for k, v in table.wing.model_dump().items() if v is not None}
    return Vehicle(
        name=file_name(table.name, source, DATA_DIR),
        mass=float(table.mass),
        gravity=float(table.gravity),
        inertia=matrix(table.inertia) * float(table.inertia_scale),
        wing=wing,
        description=table.description,
        flapping=table.flapping,
    )


def load_vehicle(name_or_path):
    """Load a shipped vehicle by name (``"hummingbird-robot"``, ``"unit"``) or a TOML file by path."""
    path = resolve_data_file(name_or_path, DATA_DIR, "vehicle")
    return vehicle_from_dict(read_toml(path), source=str(path))


def shipped_vehicles():
    """Names of the vehicles shipped with fwmav."""
    return sorted(p.stem for p in DATA_DIR.glob("*.toml"))


def in_environment(vehicle, environment):
    """``vehicle`` in a scenario's ``[environment]``: its gravity and its wings' air density
    replaced where the table gives them (None: the vehicle as it is)."""
    import dataclasses
    if environment is None:
        return vehicle
    changes = {}
    if environment.gravity is not None:
        changes["gravity"] = float(environment.gravity)
    if environment.air_density is not None:
        if vehicle.flapping is None:
            from ..errors import ConfigError
            raise ConfigError(f"[environment] air_density: vehicle {vehicle.name} has no "
                              f"[vehicle.flapping] table, and nothing else feels the air")
        changes["flapping"] = vehicle.flapping.model_copy(
            update={"air_density": float(environment.air_density)})
    return dataclasses.replace(vehicle, **changes) if changes else vehicle
