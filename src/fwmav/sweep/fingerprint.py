"""What a sweep's rows depend on: its run list and the content of every file a run reads.

:meth:`fwmav.sweep.spec.SweepSpec.fingerprint` hashes the runs (scenario names, sampled
fields, horizon, tolerance). A run also reads its scenario file and the vehicle file, so
a file edited between an interruption and the resume would give rows computed from two
different inputs in one table. :func:`sweep_inputs` adds the SHA-256 of each such file,
and :meth:`SweepInputs.changes` names the files whose content differs from the ones the
stored rows were computed with.
"""
import hashlib
import json
from dataclasses import dataclass


def file_digest(path):
    """SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class SweepInputs:
    """The fingerprint of a sweep.

    Attributes
    ----------
    runs : str
        ``SweepSpec.fingerprint()``: the run list.
    files : tuple of (str, str, str)
        ``(what, path, sha256)`` of every file a run reads, e.g.
        ``("scenario realistic-pd", ".../realistic-pd.toml", "3f...")``.
    """
    runs: str
    files: tuple = ()

    @property
    def digest(self):
        """One hash of the run list and the file contents (16 hex digits)."""
        text = json.dumps([self.runs, [[w, h] for w, _, h in self.files]])
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self):
        return {"fingerprint": self.digest, "runs_fingerprint": self.runs,
                "files": [{"what": w, "path": p, "sha256": h} for w, p, h in self.files]}

    def edited(self):
        """The files whose content is no longer the one recorded here."""
        out = []
        for _, path, digest in self.files:
            try:
                now = file_digest(path)
            except OSError:
                now = None
            if now != digest:
                out.append(path)
        return out

    def changes(self, recorded):
        """Why ``recorded`` (a ``sweep.json`` dict) is not this sweep; ``[]`` if it is.

        Names each edited file when the run list is the same; otherwise says that the
        directory holds another sweep.
        """
        if recorded.get("fingerprint") == self.digest:
            return []
        if "runs_fingerprint" not in recorded and recorded.get("fingerprint") == self.runs:
            return ["its rows were written by an earlier fwmav that did not record the "
                    "content of the scenario and vehicle files"]
        if recorded.get("runs_fingerprint") != self.runs:
            return ["it holds the results of another sweep"
                    f"{' (' + recorded['spec'] + ')' if recorded.get('spec') else ''}"]
        old = {f.get("what"): f for f in recorded.get("files", []) if isinstance(f, dict)}
        out = []
        for what, path, digest in self.files:
            if what not in old:
                out.append(f"{what} ({path}) was not an input of the stored rows")
            elif old[what].get("sha256") != digest:
                kind = what.split(" ", 1)[0]
                out.append(f"the {kind} file {path} changed since its rows were computed")
        return out or ["its inputs differ from this sweep's"]


def sweep_inputs(spec):
    """The :class:`SweepInputs` of a :class:`~fwmav.sweep.spec.SweepSpec`.

    Reads each scenario file, the file of a user's controller that a scenario names
    (``controller = "file.py:Class"``) and the vehicle file, resolved as the runs
    resolve them.
    """
    from ..config import resolve_data_file
    from ..scenarios.model import DATA_DIR as SCENARIOS
    from ..scenarios.model import load_scenario
    from ..vehicle.model import DATA_DIR as VEHICLES
    named = []
    for s in spec.scenarios:
        named.append((f"scenario {s}", resolve_data_file(s, SCENARIOS, "scenario")))
        where = load_scenario(s).attitude_controller.rpartition(":")[0]
        if where.endswith(".py"):
            named.append((f"controller {where}", where))
    for vehicle in dict.fromkeys(spec.vehicles):
        named.append((f"vehicle {vehicle}", resolve_data_file(vehicle, VEHICLES, "vehicle")))
    return SweepInputs(spec.fingerprint(),
                       tuple((what, str(path), file_digest(path)) for what, path in named))
