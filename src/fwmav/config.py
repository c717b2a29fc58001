"""Reading TOML data files (vehicles, scenarios, sweeps) with clear error messages.

What a file may contain is declared in :mod:`fwmav.schema`; this module only finds
and parses files. ``tomllib`` is the standard library's from Python 3.11 and
``tomli`` before (the same parser); import it from here.
"""
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

from .errors import ConfigError

__all__ = ["tomllib", "read_toml", "resolve_data_file"]


def read_toml(path):
    """Parse a TOML file into a dict, raising :class:`ConfigError` if unreadable or malformed.

    A file that is not UTF-8 text (TOML files are; a binary file is not) is refused with
    one message, as is malformed TOML.
    """
    path = Path(path)
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a UTF-8 text file (byte {exc.start}: "
                          f"{exc.object[exc.start:exc.start + 1]!r}); TOML files are UTF-8 "
                          "text") from None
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
