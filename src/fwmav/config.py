"""Reading TOML data files (vehicles, scenarios) with clear error messages."""
from pathlib import Path

import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

from .errors import ConfigError


def read_toml(path):
    """Parse a TOML file into a dict, raising :class:`ConfigError` if unreadable or malformed."""
    path = Path(path)
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None


def resolve_data_file(name_or_path, data_dir, kind):
    """Find a shipped data file by name (``data_dir/NAME.toml``) or use a path to a file.

    Raises :class:`ConfigError` listing the shipped names when neither exists.
    """
    candidate = Path(str(name_or_path))
    if candidate.suffix == ".toml" or candidate.exists():
        if not candidate.is_file():
            raise ConfigError(f"{kind} file {candidate} does not exist")
        return candidate
    shipped = data_dir / f"{name_or_path}.toml"
    if shipped.is_file():
        return shipped
    names = ", ".join(sorted(p.stem for p in data_dir.glob("*.toml")))
    raise ConfigError(f"unknown {kind} '{name_or_path}' (shipped: {names}; or give a path to a .toml file)")


def require(table, key, where):
    """``table[key]``, or a :class:`ConfigError` naming the missing field."""
    if key not in table:
        raise ConfigError(f"{where}: missing field '{key}'")
    return table[key]


def as_float(value, name, *, positive=False, nonnegative=False):
    """A finite float from a TOML value, checked for sign."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(x):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    if positive and x <= 0:
        raise ConfigError(f"{name} must be positive, got {x:g}")
    if nonnegative and x < 0:
        raise ConfigError(f"{name} must not be negative, got {x:g}")
    return x


def as_vector(value, name, n=3):
    """A length-``n`` float vector from a scalar (broadcast) or a list."""
    try:
        v = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number or a list of {n} numbers, got {value!r}") from None
    if not np.all(np.isfinite(v)):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return v


def as_matrix(value, name):
    """A 3×3 float matrix from a scalar (times I), a list of 3 (diagonal) or a 3×3 list."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, a list of 3 or a 3x3 list, got {value!r}") from None
    if a.ndim == 0:
        a = a * np.eye(3)
    elif a.shape == (3,):
        a = np.diag(a)
    elif a.shape != (3, 3):
        raise ConfigError(f"{name} must be a number, a list of 3 or a 3x3 list, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{name} must be finite")
    return a


def as_spd_matrix(value, name):
    """A symmetric positive-definite 3×3 matrix (a gain or an inertia), else :class:`ConfigError`."""
    a = as_matrix(value, name)
    if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
        raise ConfigError(f"{name} must be symmetric")
    eig = np.linalg.eigvalsh(a)
    if eig.min() <= 0:
        raise ConfigError(f"{name} must be positive definite (smallest eigenvalue {eig.min():g})")
    return a
