"""Output directories of the command line: one run per directory, complete or absent.

A command writes all its files into a temporary sibling of the target directory
(``.NAME.PID-XXXXXXXX.tmp``), adds the manifest ``run.json`` (command, scenarios,
vehicle, parameters, metrics window, fwmav version and the list of files), and only
then swaps it into place. A reader therefore finds either the previous run whole, or
the new one whole, never a mix of the two; an interrupted or failed command removes
its temporary directory and leaves the target as it was. A command killed outright
(``kill -9``) cannot clean up: the next command into the same directory removes the
temporary siblings of processes that no longer run.

A directory is replaced only if fwmav wrote it: it is empty, or holds ``run.json``
and nothing but the files listed there. Anything else (``--out .``, a home directory,
a run directory with a file added by hand) is refused before a run starts.
"""
import json
import os
import shutil
import uuid
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from .engine.result import atomic_output, remove_stale_temporaries
from .errors import ConfigError
from .interrupt import uninterrupted

MANIFEST = "run.json"


def _entries(directory):
    """Relative paths (POSIX) of everything under ``directory``, sorted."""
    return sorted(p.relative_to(directory).as_posix() for p in directory.rglob("*"))


def _foreign(directory):
    """Entries of ``directory`` that no fwmav manifest there accounts for."""
    top = sorted(p.name for p in directory.iterdir())
    if not top:
        return []
    try:
        listed = json.loads((directory / MANIFEST).read_text(encoding="utf-8"))["files"]
        own = {MANIFEST, *listed}
    except (OSError, ValueError, KeyError, TypeError):
        return top
    own |= {parent.as_posix() for name in own for parent in Path(name).parents}
    return [e for e in _entries(directory) if e not in own]


def check_target(path):
    """Check that ``path`` may receive a run (see :func:`_check_target`); a path the
    system cannot even look at (a name too long, a loop of links), or no name at all, is a
    ConfigError too."""
    if not str(path).strip():
        raise ConfigError("output: give a directory to write the run into (got an empty name)")
    try:
        return _check_target(path)
    except OSError as exc:
        raise ConfigError(f"output {str(path)[:120]}: {exc.strerror or exc}") from None


def _check_target(path):
    """Check that ``path`` may receive a run, before anything is computed or created.

    Returns
    -------
    pathlib.Path
        ``path``, absolute, with links and ``..`` resolved.

    Raises
    ------
    ConfigError
        If ``path`` is a file, a directory that fwmav did not write, or lies under a
        directory that cannot be written.
    """
    # The real place: ``run/../run`` and a link to a run directory name the directory
    # itself, beside which the new run is written and swapped in.
    target = Path(os.path.realpath(Path(path).expanduser()))
    if target.exists() and not target.is_dir():
        raise ConfigError(f"output {path}: is a file, not a directory")
    if target.is_dir():
        foreign = _foreign(target)
        if foreign:
            shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
            what = ("a sweep's results" if (target / "sweep.json").exists() else
                    "files that fwmav did not write")
            raise ConfigError(
                f"refusing to replace {path}: it holds {what} ({shown}); give a new or "
                f"empty directory with --out")
    ancestor = target.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not (ancestor.is_dir() and os.access(ancestor, os.W_OK | os.X_OK)):
        raise ConfigError(f"cannot write output {path}: {ancestor} is not a writable directory")
    return target


def _version():
    from . import __version__
    return __version__


@contextmanager
def run_directory(path, manifest):
    """Yield a temporary directory whose content replaces ``path`` once the block succeeds.

    Parameters
    ----------
    path : str or os.PathLike
        The run directory (created with its parents if missing).
    manifest : dict
        What to record in ``run.json`` besides the version, the time and the files;
        JSON-serialisable.

    Raises
    ------
    ConfigError
        From :func:`check_target`, on entry and again before the swap.
    """
    target = check_target(path)
    created = [p for p in (target.parent, *target.parent.parents) if not p.exists()]
    target.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(target.parent, target.name)   # of killed commands
    tag = f"{os.getpid()}-{uuid.uuid4().hex[:8]}"
    tmp = target.with_name(f".{target.name}.{tag}.tmp")
    try:
        tmp.mkdir()
        yield tmp
        record = {"fwmav_version": _version(), **manifest,
                  "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                  "files": [e for e in _entries(tmp) if (tmp / e).is_file()]}
        with atomic_output(tmp / MANIFEST) as part:
            part.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
        check_target(target)
        old = target.with_name(f".{target.name}.{tag}.old")
        with uninterrupted():
            if target.exists():
                os.rename(target, old)
            os.rename(tmp, target)
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        for parent in created:          # deepest first; only the empty ones it made
            try:
                parent.rmdir()
            except OSError:
                break
        raise


def outcome_record(result):
    """How a run ended, as ``run.json`` records it beside its scenario: the attitude
    controller, the outcome's code and label (:class:`fwmav.status.Outcome`), its message,
    the time reached and the solver's counters."""
    from .status import Outcome
    try:
        outcome = Outcome(result.status).label
    except ValueError:
        outcome = f"status_{result.status}"
    return {"attitude_controller": result.attitude_controller, "status": result.status,
            "outcome": outcome, "message": result.message,
            "t_stop": result.t_stop if np.isfinite(result.t_stop) else None,
            "stats": {k: int(v) for k, v in result.stats.items()}}


def read_manifest(directory):
    """The ``run.json`` of a run directory, as a dict; a ConfigError naming the directory
    when there is none or it cannot be read."""
    path = Path(directory) / MANIFEST
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{directory}: no {MANIFEST} here; give a directory that "
                          f"fwmav simulate wrote") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ConfigError(f"{path}: not a run manifest fwmav can read ({exc})") from None
    if not isinstance(record, dict) or not isinstance(record.get("scenarios"), list):
        raise ConfigError(f"{path}: not a run manifest of fwmav (no list of scenarios)")
    return record


def load(directory):
    """The run that ``fwmav simulate`` wrote into ``directory``, with its metadata.

    Parameters
    ----------
    directory : str or os.PathLike
        A run directory: ``timeseries.csv`` beside its ``run.json``.

    Returns
    -------
    SimulationResult
        Its signals, named as the run named them (scenario, vehicle, label, attitude
        controller), its outcome (status, message, time reached) and, as ``metadata``, the
        whole of ``run.json`` (command, parameters, components, version, ...).

    Raises
    ------
    ConfigError
        If the directory holds no run of ``fwmav simulate`` (a reproduce or sweep
        directory, a missing or unreadable ``run.json`` or ``timeseries.csv``).
    """
    from .engine.result import SimulationResult
    directory = Path(directory)
    if (directory / "sweep.json").exists():
        raise ConfigError(f"{directory}: a sweep's results, not one run; its rows are in "
                          f"{directory / 'results.parquet'}")
    record = read_manifest(directory)
    series = directory / "timeseries.csv"
    if not series.is_file():
        raise ConfigError(f"{directory}: no timeseries.csv (fwmav {record.get('command')} "
                          f"writes none); fwmav simulate SCENARIO --out DIR writes one")
    try:
        return SimulationResult.from_csv(series)
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ConfigError(f"{series}: {exc}") from None


def result_metadata(record):
    """The keywords of :class:`~fwmav.engine.result.SimulationResult` that a one-run
    ``run.json`` gives (empty if it records several runs)."""
    if len(record.get("scenarios", ())) != 1:
        return {}
    entry = record["scenarios"][0]
    t_stop = entry.get("t_stop")
    # a run.json of an earlier version has no outcome: its attitude component names it
    attitude = entry.get("attitude_controller") or (
        (entry.get("components") or {}).get("attitude") or {}).get("component", "")
    return {"scenario": str(entry.get("name", "")), "vehicle": str(record.get("vehicle", "")),
            "attitude_controller": str(attitude),
            "label": str(entry.get("label", "")), "status": int(entry.get("status", 0)),
            "message": str(entry.get("message", "ok")),
            "t_stop": None if t_stop is None else float(t_stop),
            "stats": dict(entry.get("stats", {})), "metadata": record}
