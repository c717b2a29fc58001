"""Where a sweep keeps its rows: atomic part files, so that an interrupted sweep resumes.

``DIR/sweep.json`` records the fingerprint of the sweep (:mod:`.fingerprint`: its runs
and the content of the files they read); ``DIR/parts/*.parquet`` hold the finished
runs, each file written to a temporary name and renamed (a reader never sees half a
file) and stamped with the fingerprint; ``DIR/results.parquet`` is the consolidated
table, one row per run, sorted by ``run_id``, written when every run is done.

Faults it survives:

- a part file that cannot be read (truncated, overwritten) is reported, renamed
  ``*.corrupt`` and its runs count as not done, so they run again;
- a missing or unreadable ``sweep.json`` is rebuilt when every part carries this sweep's
  fingerprint, and refused otherwise (the rows could belong to another sweep);
- a value column that is not all numbers (``values = ["auto", 0.004]``) is stored as
  text, in every part file alike, so no value the spec allows fails a save.

The ids of the stored runs are read once and kept (:meth:`ResultStore.done_ids`), and
many small part files are merged into one (:meth:`ResultStore.compact`), so resuming
costs little more than the runs that are left.
"""
import json
import math
import numbers
import os
import uuid
import warnings
from pathlib import Path

import pandas as pd

from ..engine.result import atomic_output
from ..errors import ConfigError
from .fingerprint import SweepInputs
from .lock import DirectoryLock

#: Key of the sweep fingerprint in the metadata of every part file.
FINGERPRINT_KEY = b"fwmav.sweep.fingerprint"
#: Part files beyond which :meth:`ResultStore.compact` merges them.
COMPACT_AT = 16


def text(value):
    """A stored value as text: strings as they are, everything else as JSON."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    if isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        return str(int(value))
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return repr(float(value))
    return json.dumps(value, sort_keys=True, default=str)


def _storable(values):
    """``values`` as they can be stored: all numbers, all booleans, or else all text."""
    present = [v for v in values if text(v) is not None]
    if all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in present):
        return pd.to_numeric(pd.Series(values, dtype=object))
    if all(isinstance(v, bool) for v in present):
        return pd.Series(values, dtype=object)
    return pd.Series([text(v) for v in values], dtype=object)


def _plain(column):
    return pd.api.types.is_numeric_dtype(column) or pd.api.types.is_bool_dtype(column)


def frame_of(rows):
    """The rows as a table in which every column has one storable type."""
    frame = pd.DataFrame(rows)
    for name in frame.columns:
        if not _plain(frame[name]):
            frame[name] = _storable(list(frame[name])).values
    return frame


def _consistent(frames):
    """Make a column that holds text in one part text in every part (as :func:`text`)."""
    textual = {c for f in frames for c in f.columns
               if not _plain(f[c]) and any(isinstance(v, str) for v in f[c])}
    textual -= {"scenario", "reason", "outcome"}
    for f in frames:
        for c in textual & set(f.columns):
            f[c] = pd.Series([text(v) for v in f[c]], dtype=object, index=f.index)
    return frames


#: What a sweep directory holds; anything else there means the directory is not a sweep's.
SWEEP_ENTRIES = {"parts", "sweep.json", "results.parquet", "figures", ".lock"}


def _check_directory(directory):
    """Refuse a file, or a directory holding anything but a sweep (``--out .``, a run of
    ``fwmav simulate``), before anything is written there."""
    if directory.exists() and not directory.is_dir():
        raise ConfigError(f"output {directory}: is a file, not a directory")
    if directory.is_dir():
        own = tuple(f"{prefix}{name}." for name in ("sweep.json", "results.parquet")
                    for prefix in ("", "."))   # sweep.json.corrupt, files being written
        foreign = sorted(p.name for p in directory.iterdir()
                         if p.name not in SWEEP_ENTRIES and not p.name.startswith(own))
        if foreign:
            shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
            raise ConfigError(f"refusing to write a sweep into {directory}: it holds files "
                              f"that are not a sweep's ({shown}); give a new or empty "
                              f"directory with --out")


class ResultStore:
    """The rows of one sweep in ``outdir`` (created if missing).

    Parameters
    ----------
    outdir : path
    fingerprint : SweepInputs or str
        What the rows depend on (:func:`.fingerprint.sweep_inputs`); a plain string is
        taken as the fingerprint of the run list alone.
    n_runs : int
    source : str
        The spec file, recorded for the messages.
    warn : callable, optional
        Called with one line for each fault repaired (default: :func:`warnings.warn`).

    Raises :class:`ConfigError` if ``outdir`` holds the rows of a different sweep, or of
    this sweep computed from files that have changed since (naming them).
    """

    def __init__(self, outdir, fingerprint, n_runs, source="", warn=None):
        self.dir = Path(outdir)
        self.parts = self.dir / "parts"
        _check_directory(self.dir)
        self.parts.mkdir(parents=True, exist_ok=True)
        self.inputs = fingerprint if isinstance(fingerprint, SweepInputs) else \
            SweepInputs(str(fingerprint))
        self.lock = DirectoryLock(self.dir)
        self._warn = warn or (lambda line: warnings.warn(line, RuntimeWarning, stacklevel=3))
        self._index = {}     # part file name -> run ids in it
        self._open_manifest(n_runs, str(source))

    def warn(self, line):
        """Report a fault in one line (as given by ``warn``)."""
        self._warn(line)

    # -- sweep.json -------------------------------------------------------------------
    def _open_manifest(self, n_runs, source):
        manifest = self.dir / "sweep.json"
        recorded, why = self._read_manifest(manifest)
        if recorded is None:
            with self.lock:
                recorded, why = self._read_manifest(manifest)
                if recorded is None:
                    self._rebuild_manifest(manifest, why, n_runs, source)
                    return
        changes = self.inputs.changes(recorded)
        if changes:
            edited = recorded.get("runs_fingerprint") == self.inputs.runs
            raise ConfigError(f"{self.dir} cannot resume this sweep: {'; '.join(changes)}; "
                              + ("restore the file, or choose another --out to start again"
                                 if edited else "choose another --out"))

    @staticmethod
    def _read_manifest(manifest):
        """``(dict, None)``, or ``(None, why)`` for a missing or unreadable manifest."""
        try:
            recorded = json.loads(manifest.read_text())
        except FileNotFoundError:
            return None, None
        except (OSError, ValueError) as exc:      # UnicodeDecodeError is a ValueError
            return None, f"unreadable: {exc}"
        if not isinstance(recorded, dict) or not isinstance(recorded.get("fingerprint"), str):
            return None, "it records no fingerprint"
        return recorded, None

    def _rebuild_manifest(self, manifest, why, n_runs, source):
        foreign = [p.name for p in self._part_files() if self._stamp(p) != self.inputs.digest]
        if foreign:
            state = f"is {why}" if why else "is missing"
            raise ConfigError(f"{manifest} {state}, and {len(foreign)} part files in "
                              f"{self.parts} (e.g. {foreign[0]}) do not carry this sweep's "
                              f"fingerprint; restore it or choose another --out")
        if why:
            aside = manifest.with_name(manifest.name + ".corrupt")
            os.replace(manifest, aside)
            self._warn(f"{manifest} was {why}; moved it to {aside.name} and rebuilt it "
                       f"(every stored row carries this sweep's fingerprint)")
        info = {**self.inputs.to_json(), "runs": n_runs, "spec": source}
        with atomic_output(manifest) as tmp:
            tmp.write_text(json.dumps(info, indent=1))

    # -- part files -------------------------------------------------------------------
    def _part_files(self):
        return sorted(self.parts.glob("part-*.parquet"))

    @staticmethod
    def _stamp(path):
        """The fingerprint a part file carries (``None`` if none or unreadable)."""
        import pyarrow.parquet as pq
        try:
            meta = pq.read_schema(path).metadata or {}
        except Exception:      # unreadable: reported when its rows are read
            return None
        value = meta.get(FINGERPRINT_KEY)
        return value.decode() if value is not None else None

    def _set_aside(self, path, why):
        aside = path.with_name(path.name + ".corrupt")
        os.replace(path, aside)
        self._index.pop(path.name, None)
        self._warn(f"{path} is {why}; moved it to {aside.name}, its runs will run again")

    def _read(self, path, columns=None):
        """A part file as a table, or ``None`` if it vanished or was set aside as corrupt."""
        import pyarrow.parquet as pq
        try:
            table = pq.read_table(path, columns=columns)
            if "run_id" not in table.column_names:
                raise ValueError("it has no run_id column")
        except FileNotFoundError:     # merged away by :meth:`compact` since it was listed
            return None
        except Exception as exc:      # noqa: BLE001 - any failure to read is a corrupt part
            self._set_aside(path, f"unreadable ({type(exc).__name__}: {exc})")
            return None
        stamp = (table.schema.metadata or {}).get(FINGERPRINT_KEY)
        if stamp is not None and stamp.decode() != self.inputs.digest:
            self._set_aside(path, "from another sweep")
            return None
        return table

    def _scan(self):
        """Bring the index up to date: read the ids of new part files only."""
        names = {p.name for p in self._part_files()}
        for gone in set(self._index) - names:
            del self._index[gone]
        for name in sorted(names - set(self._index)):
            table = self._read(self.parts / name)
            if table is not None:
                self._index[name] = frozenset(int(i) for i in table.column("run_id").to_pylist())

    def done_ids(self):
        """The ids of the stored runs."""
        self._scan()
        return set().union(*self._index.values())

    def _frames(self):
        self._scan()
        frames = []
        for name in sorted(self._index):
            table = self._read(self.parts / name)
            if table is not None:
                frames.append(table.to_pandas())
        return _consistent(frames)

    def table(self):
        """Every stored row, one per run (the first copy if a run was stored twice)."""
        frames = self._frames()
        if not frames:
            return pd.DataFrame({"run_id": pd.Series(dtype="int64")})
        table = pd.concat(frames, ignore_index=True)
        return (table.drop_duplicates("run_id", keep="first")
                .sort_values("run_id").reset_index(drop=True))

    def _write(self, frame, name):
        """Write ``frame`` as part file ``name`` atomically, stamped with the fingerprint."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        try:
            table = pa.Table.from_pandas(frame, preserve_index=False)
        except (pa.ArrowException, TypeError, ValueError, OverflowError):   # never lose rows
            frame = frame.copy()
            for c in frame.columns:
                if not _plain(frame[c]):
                    frame[c] = pd.Series([text(v) for v in frame[c]], dtype=object)
            table = pa.Table.from_pandas(frame, preserve_index=False)
        table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                               FINGERPRINT_KEY: self.inputs.digest.encode()})
        path = self.parts / name
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            pq.write_table(table, tmp)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
        self._index[name] = frozenset(int(i) for i in frame["run_id"])

    def append(self, rows):
        """Store finished rows as one new part file (atomically)."""
        if not rows:
            return
        frame = frame_of(rows)
        self._write(frame, f"part-{int(frame['run_id'].min()):08d}-{uuid.uuid4().hex[:8]}"
                           f".parquet")

    def compact(self, at=COMPACT_AT):
        """Merge the part files into one when there are more than ``at`` (under the lock).

        The merged file is written before the others are removed, so an interruption
        leaves at worst duplicate rows, which :meth:`table` drops.
        """
        with self.lock:
            for stale in self.parts.glob(".part-*.tmp"):     # of a sweep killed mid-write
                stale.unlink(missing_ok=True)
            self._scan()
            if len(self._index) <= at:
                return
            old = sorted(self._index)
            self._write(self.table(), f"part-00000000-{uuid.uuid4().hex[:8]}-merged.parquet")
            for name in old:
                (self.parts / name).unlink(missing_ok=True)
                del self._index[name]

    def consolidate(self):
        """Write ``results.parquet`` (and return the table)."""
        table = self.table()
        with atomic_output(self.dir / "results.parquet") as tmp:
            table.to_parquet(tmp, index=False)
        return table
