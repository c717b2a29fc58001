"""Reading TOML data files (vehicles, scenarios, sweeps) with clear error messages.

What a file may contain is declared in :mod:`fwmav.schema`; this module only finds
and parses files. ``tomllib`` is the standard library's from Python 3.11 and
``tomli`` before (the same parser); import it from here.
"""
import os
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
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a directory, not a TOML file") from None
    except RecursionError:
        raise ConfigError(f"{path}: arrays or tables nested too deeply") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a UTF-8 text file (byte {exc.start}: "
                          f"{exc.object[exc.start:exc.start + 1]!r}); TOML files are UTF-8 "
                          "text") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from None
    except (OSError, ValueError) as exc:      # ValueError: a NUL byte in the path
        raise ConfigError(f"{str(path)[:200]}: cannot read: "
                          f"{getattr(exc, 'strerror', None) or exc}") from None


def file_name(declared, source, data_dir):
    """The name of a file's scenario or vehicle: the ``name`` it declares, else its file's
    stem. A file outside ``data_dir`` that declares a shipped name (a copy of a shipped file,
    ``fwmav show NAME > mine.toml``) is named by its own file: a shipped name is the shipped
    file's, so that a copy's runs neither replace the shipped one's directories nor go under
    its name in ``run.json``."""
    path = Path(str(source))
    if declared is None:
        return path.stem
    try:
        copied = ((data_dir / f"{declared}.toml").is_file()
                  and path.resolve().parent != Path(data_dir).resolve())
    except (OSError, ValueError):
        copied = False
    return path.stem if copied else declared


def resolve_data_file(name_or_path, data_dir, kind):
    """Find a shipped data file by name (``data_dir/NAME.toml``) or use a path to a file.

    A name ending in ``.toml`` or naming an existing file is a path; any other name is
    looked up among the shipped files first (a directory of that name in the working
    directory does not hide a shipped file).

    Raises :class:`ConfigError` listing the shipped names when neither exists, and for
    a name that cannot be a path (empty, too long, a NUL byte, not a string or path).
    """
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise ConfigError(f"a {kind} is a shipped name or a path to a .toml file, got "
                          f"{type(name_or_path).__name__}")
    text = os.fspath(name_or_path)
    if not str(text).strip():
        raise ConfigError(f"empty {kind} name: give a shipped name or a path to a .toml file")
    candidate = Path(text)
    try:
        if candidate.is_file():
            return candidate
        shipped = data_dir / f"{text}.toml"
        if candidate.suffix != ".toml" and candidate.name == str(text) and shipped.is_file():
            return shipped
        exists = candidate.exists()
    except (OSError, ValueError) as exc:      # too long, NUL byte, ...
        raise ConfigError(f"{kind} {str(text)[:80]!r}{'...' if len(str(text)) > 80 else ''}: "
                          f"not a usable path ({exc.__class__.__name__}: "
                          f"{getattr(exc, 'strerror', None) or exc})") from None
    if exists:
        what = "a directory" if candidate.is_dir() else "not a regular file"
        raise ConfigError(f"{kind} file {candidate}: {what}, not a TOML file")
    if candidate.suffix == ".toml" or len(candidate.parts) > 1:
        raise ConfigError(f"{kind} file {candidate} does not exist")
    names = ", ".join(sorted(p.stem for p in data_dir.glob("*.toml")))
    raise ConfigError(f"unknown {kind} '{text}' (shipped: {names}; or give a path to a .toml "
                      f"file)")
