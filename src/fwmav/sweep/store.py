"""Where a sweep keeps its rows: atomic part files, so that an interrupted sweep resumes.

``DIR/sweep.json`` records the fingerprint of the sweep; ``DIR/parts/*.parquet`` hold
the finished runs, each file written to a temporary name and renamed (a reader never
sees half a file); ``DIR/results.parquet`` is the consolidated table, one row per run,
sorted by ``run_id``, written when every run is done.
"""
import json
import os
import uuid
from pathlib import Path

import pandas as pd

from ..engine.result import atomic_output
from ..errors import ConfigError


class ResultStore:
    """The rows of one sweep in ``outdir`` (created if missing).

    Raises :class:`ConfigError` if ``outdir`` holds the rows of a different sweep.
    """

    def __init__(self, outdir, fingerprint, n_runs, source=""):
        self.dir = Path(outdir)
        self.parts = self.dir / "parts"
        self.parts.mkdir(parents=True, exist_ok=True)
        manifest = self.dir / "sweep.json"
        info = {"fingerprint": fingerprint, "runs": n_runs, "spec": str(source)}
        if manifest.exists():
            old = json.loads(manifest.read_text())
            if old.get("fingerprint") != fingerprint:
                raise ConfigError(f"{self.dir} holds the results of another sweep "
                                  f"({old.get('spec')}); choose another --out")
        else:
            with atomic_output(manifest) as tmp:
                tmp.write_text(json.dumps(info, indent=1))

    def _part_files(self):
        return sorted(self.parts.glob("part-*.parquet"))

    def table(self):
        """Every stored row, one per run (the first copy if a run was stored twice)."""
        files = self._part_files()
        if not files:
            return pd.DataFrame({"run_id": pd.Series(dtype="int64")})
        frames = [pd.read_parquet(f) for f in files]
        table = pd.concat(frames, ignore_index=True)
        return (table.drop_duplicates("run_id", keep="first")
                .sort_values("run_id").reset_index(drop=True))

    def done_ids(self):
        return set(int(i) for i in self.table()["run_id"])

    def append(self, rows):
        """Store finished rows as one new part file (atomically)."""
        if not rows:
            return
        frame = pd.DataFrame(rows)
        first = int(frame["run_id"].min())
        path = self.parts / f"part-{first:08d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            frame.to_parquet(tmp, index=False)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)

    def consolidate(self):
        """Write ``results.parquet`` (and return the table)."""
        table = self.table()
        with atomic_output(self.dir / "results.parquet") as tmp:
            table.to_parquet(tmp, index=False)
        return table
