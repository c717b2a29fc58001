"""The vehicle record and its TOML loader.

A vehicle is data: a TOML file with a ``[vehicle]`` table. Shipped vehicles live
in ``fwmav/vehicle/data``; ``load_vehicle("unit")`` finds them by name and
``load_vehicle("my.toml")`` reads a user's file.
"""
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import as_float, as_spd_matrix, read_toml, require, resolve_data_file
from ..errors import ConfigError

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
    """

    name: str
    mass: float
    gravity: float
    inertia: np.ndarray
    wing: dict = field(default_factory=dict)
    description: str = ""

    def __post_init__(self):
        self.inertia.setflags(write=False)


def vehicle_from_dict(data, source="vehicle"):
    """Build and validate a :class:`Vehicle` from the parsed TOML of a vehicle file."""
    table = require(data, "vehicle", source)
    where = f"{source} [vehicle]"
    scale = as_float(table.get("inertia_scale", 1.0), f"{where} inertia_scale", positive=True)
    raw = require(table, "inertia", where)
    try:
        inertia = as_spd_matrix(np.asarray(raw, dtype=float) * scale, f"{where} inertia")
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(f"{where} inertia must be a 3x3 list of numbers") from None
    wing = {k: as_float(v, f"{where} wing.{k}", positive=True)
            for k, v in table.get("wing", {}).items()}
    return Vehicle(
        name=str(table.get("name", Path(str(source)).stem)),
        mass=as_float(require(table, "mass", where), f"{where} mass", positive=True),
        gravity=as_float(table.get("gravity", 9.81), f"{where} gravity", nonnegative=True),
        inertia=inertia,
        wing=wing,
        description=str(table.get("description", "")),
    )


def load_vehicle(name_or_path):
    """Load a shipped vehicle by name (``"hummingbird-robot"``, ``"unit"``) or a TOML file by path."""
    path = resolve_data_file(name_or_path, DATA_DIR, "vehicle")
    return vehicle_from_dict(read_toml(path), source=str(path))


def shipped_vehicles():
    """Names of the vehicles shipped with fwmav."""
    return sorted(p.stem for p in DATA_DIR.glob("*.toml"))
