"""The result of one closed-loop simulation: named signals on a common time grid.

In the spirit of python-control's ``TimeResponseData``: one immutable object holds the
sample times, every recorded signal by name, and how the run ended. It converts to a
:class:`pandas.DataFrame` and round-trips through CSV bit-exactly.

Signal conventions (He et al. 2017): the attitude ``q_r = [roll, pitch, yaw]`` (rad),
the position ``q_t = [x, y, z]`` (m); the tracking errors ``e_r1 = q_r - q_rd`` and
``e_t1 = q_t - q_td`` (eqs. 6, 64); control inputs are torques (N m) for the attitude
axes and forces (N) for the position axes.
"""

from __future__ import annotations

import math
import os
import shutil
import uuid
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

ATTITUDE_AXES = ("roll", "pitch", "yaw")
POSITION_AXES = ("x", "y", "z")
AXES = ATTITUDE_AXES + POSITION_AXES

#: The paper's four attitude controllers: PD (81), model-based (18),
#: NN with full state feedback (24) and NN with output feedback (46).
ATTITUDE_CONTROLLERS = ("pd", "model-based", "nn-full-state", "nn-output-feedback")

SIGNAL_NAMES = (
    *AXES,  # state q_r (rad), q_t (m)
    "roll_rate", "pitch_rate", "yaw_rate", "vx", "vy", "vz",  # rad/s, m/s
    *(f"{axis}_ref" for axis in AXES),  # desired trajectory (78)-(79)
    *(f"e_{axis}" for axis in AXES),  # tracking error, state - reference
    *(f"u_{axis}" for axis in AXES),  # control input (commanded), N m / N
    *(f"u_applied_{axis}" for axis in AXES),  # input after the actuators, N m / N
    *(f"d_{axis}" for axis in AXES),  # true disturbance (80)
    *(f"d_hat_{axis}" for axis in AXES),  # observer estimate, NaN without observer
)


@contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path whose content replaces ``path`` only on success.

    The temporary file lives in the directory of ``path``, so the final
    :func:`os.replace` is atomic: readers see either the old file or the complete
    new one. If the body raises, the temporary file is removed and ``path`` is left
    untouched.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write. Its directory must exist.

    Returns
    -------
    contextmanager of pathlib.Path
        The temporary path to write to.
    """
    target = Path(path)
    tmp = target.with_name(f".{target.name}.{os.getpid()}-{uuid.uuid4().hex[:8]}.tmp")
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))  # honours umask
    try:
        yield tmp
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def process_gone(pid: int) -> bool:
    """True if no process ``pid`` runs (its temporary files can be removed)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except (PermissionError, OverflowError):
        return False
    return False


def remove_stale_temporaries(directory: str | os.PathLike,
                             name: str | None = None) -> list[str]:
    """Remove what killed writers left in ``directory``: the temporary files of
    :func:`atomic_output` and the temporary run directories of :mod:`fwmav.output`
    (``.NAME.PID-XXXXXXXX.tmp`` or ``.old``) whose process no longer runs, only those of
    ``NAME = name`` if given; return their names."""
    removed = []
    for entry in Path(directory).glob(".*.*-*.*"):
        stem, _, suffix = entry.name[1:].rpartition(".")
        own, _, tag = stem.rpartition(".")
        pid = tag.partition("-")[0]
        if (suffix in ("tmp", "old") and pid.isdigit() and (name is None or own == name)
                and process_gone(int(pid))):
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)
            removed.append(entry.name)
    return removed


def _format_row(values: list[float]) -> str:
    # repr() is the shortest string that round-trips exactly; NaN becomes an empty field
    # (no finite or infinite float's repr contains "nan").
    return ",".join(map(repr, values)).replace("nan", "") + "\n"


def _parse_field(text: str) -> float:
    return float(text) if text.strip() else math.nan


@dataclass(frozen=True, eq=False, repr=False)
class SimulationResult:
    """Named signals of one simulation run and how it ended.

    Parameters
    ----------
    scenario : str
        Name of the scenario that was run.
    vehicle : str
        Name of the vehicle model.
    attitude_controller : str
        The attitude controller, normally one of :data:`ATTITUDE_CONTROLLERS`.
    t : array_like, shape (n,)
        Sample times (s), non-decreasing.
    signals : Mapping[str, array_like]
        Every name in :data:`SIGNAL_NAMES`, each of shape (n,). Further signals are
        kept after them, in the given order.
    status : int, default 0
        0 on success; any other value means the run stopped early.
    message : str, default "ok"
        Human-readable outcome, e.g. ``"diverged at t = 0.83 s: |pitch| reached 85 deg"``.
    t_stop : float, optional
        Time reached; defaults to the last sample time (NaN if there is none).
    stats : Mapping[str, int], optional
        Solver counters (steps, right-hand-side evaluations, ...), free-form.
    label : str, optional
        How figures and tables name the run: the scenario and the fields set on it
        (:attr:`fwmav.scenarios.model.Scenario.label`); defaults to ``scenario``.
    metadata : Mapping, optional
        What else is known of the run: the ``run.json`` of the directory it was read from
        (:func:`fwmav.load`), empty for a run just simulated.

    Raises
    ------
    ValueError
        If ``t`` is not one-dimensional, finite and non-decreasing, a name of
        :data:`SIGNAL_NAMES` is missing, or a signal does not have the length of ``t``.

    Notes
    -----
    Arrays are copied and made read-only; equality is identity.
    """

    scenario: str
    vehicle: str
    attitude_controller: str
    t: np.ndarray
    signals: Mapping[str, np.ndarray]
    status: int = 0
    message: str = "ok"
    t_stop: float | None = None
    stats: Mapping[str, int] = field(default_factory=dict)
    label: str = ""
    metadata: Mapping[str, object] = field(default_factory=dict)

    def __reduce__(self):
        # Read-only mappings do not pickle; rebuild from plain dicts (results cross processes).
        return (type(self), (self.scenario, self.vehicle, self.attitude_controller, self.t,
                             dict(self.signals), self.status, self.message, self.t_stop,
                             dict(self.stats), self.label, dict(self.metadata)))

    def __post_init__(self) -> None:
        t = _frozen_array(self.t, "t")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0):
            raise ValueError("t must be finite and non-decreasing")
        missing = [name for name in SIGNAL_NAMES if name not in self.signals]
        if missing:
            raise ValueError(f"missing signals: {', '.join(missing)}")
        if "t" in self.signals:
            raise ValueError("'t' is the time axis, not a signal")
        ordered = list(SIGNAL_NAMES) + [n for n in self.signals if n not in SIGNAL_NAMES]
        signals = {}
        for name in ordered:
            values = _frozen_array(self.signals[name], name)
            if values.shape != t.shape:
                raise ValueError(
                    f"signal {name!r} has shape {values.shape}, expected {t.shape} like t"
                )
            signals[name] = values
        t_stop = self.t_stop
        if t_stop is None:
            t_stop = float(t[-1]) if t.size else math.nan
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "signals", MappingProxyType(signals))
        object.__setattr__(self, "status", int(self.status))
        object.__setattr__(self, "t_stop", float(t_stop))
        object.__setattr__(self, "stats", MappingProxyType(dict(self.stats)))
        object.__setattr__(self, "label", str(self.label or self.scenario))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    def __getitem__(self, name: str) -> np.ndarray:
        """Return the signal ``name`` (``"t"`` gives the sample times)."""
        if name == "t":
            return self.t
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(
                f"no signal {name!r}; valid names: t, {', '.join(self.names)}"
            ) from None

    def __repr__(self) -> str:
        return (
            f"SimulationResult(scenario={self.scenario!r}, vehicle={self.vehicle!r}, "
            f"attitude_controller={self.attitude_controller!r}, samples={self.t.size}, "
            f"t_stop={self.t_stop:g}, status={self.status}, message={self.message!r})"
        )

    @property
    def names(self) -> tuple[str, ...]:
        """Signal names, :data:`SIGNAL_NAMES` first (``"t"`` excluded)."""
        return tuple(self.signals)

    @property
    def succeeded(self) -> bool:
        """True if the run reached its end (``status == 0``)."""
        return self.status == 0

    def to_pandas(self):
        """Return the signals as a table.

        Returns
        -------
        pandas.DataFrame
            Column ``t`` first, then the signals in :attr:`names` order.
        """
        import pandas as pd

        return pd.DataFrame({"t": self.t, **self.signals})

    def to_csv(self, path: str | os.PathLike) -> None:
        """Write the signals to CSV, exactly and atomically.

        Parameters
        ----------
        path : str or os.PathLike
            Target file. A header row ``t,<names...>`` is followed by one row per
            sample; every value is written at full double precision (shortest
            round-trip representation), NaN as an empty field. The file is replaced
            only once completely written.
        """
        columns = np.column_stack([self.t, *self.signals.values()])
        with atomic_output(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(",".join(("t", *self.names)) + "\n")
            f.writelines(map(_format_row, columns.tolist()))

    @classmethod
    def from_csv(
        cls,
        path: str | os.PathLike,
        **metadata,
    ) -> SimulationResult:
        """Read a result written by :meth:`to_csv`.

        The CSV holds only the signals. The run's metadata (scenario, vehicle, label,
        attitude controller, outcome, ...) come from the ``run.json`` beside it where a
        command wrote one (:func:`fwmav.load`); keywords replace them.

        Parameters
        ----------
        path : str or os.PathLike
            File written by :meth:`to_csv` (first column ``t``; empty fields are NaN).
        **metadata
            Any of ``scenario, vehicle, attitude_controller, status, message, t_stop,
            stats, label, metadata``, as in :class:`SimulationResult`.

        Returns
        -------
        SimulationResult
        """
        with open(path, encoding="utf-8") as f:
            header = f.readline().rstrip("\r\n").split(",")
            if header[0] != "t":
                raise ValueError(f"{path}: first column must be 't', found {header[0]!r}")
            rows = f.readlines()
        if rows:
            data = np.loadtxt(
                rows, delimiter=",", dtype=np.float64, converters=_parse_field, ndmin=2
            )
        else:
            data = np.empty((0, len(header)))
        if data.shape[1] != len(header):
            raise ValueError(f"{path}: {data.shape[1]} columns but {len(header)} names")
        known = {"scenario": "", "vehicle": "", "attitude_controller": "", "status": 0,
                 "message": "ok", "t_stop": None, "stats": {}, "label": "", "metadata": {}}
        unknown = sorted(set(metadata) - set(known))
        if unknown:
            raise TypeError(f"from_csv() got unexpected keywords: {', '.join(unknown)}")
        beside = Path(path).with_name("run.json")
        if beside.is_file():
            from fwmav.output import read_manifest, result_metadata
            known.update(result_metadata(read_manifest(beside.parent)))
        known.update(metadata)
        return cls(t=data[:, 0],
                   signals={name: data[:, i] for i, name in enumerate(header) if i > 0},
                   **known)


def _frozen_array(values, name: str) -> np.ndarray:
    array = np.array(values, dtype=np.float64)  # always a copy
    if array.ndim != 1:
        raise ValueError(f"{name!r} must be one-dimensional, got shape {array.shape}")
    array.flags.writeable = False
    return array
