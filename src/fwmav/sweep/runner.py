"""Run the runs of a sweep: locally on processes or on a Dask distributed cluster.

Every run goes through the single-run path (:func:`fwmav.simulation.simulate`) and
becomes one row: its sampled parameters, the metrics of
:mod:`fwmav.analysis.metrics` per loop and axis, and how it ended. A run that
diverges or fails is a row with its reason and time; it never stops the sweep.
Rows are stored as they arrive (:class:`~.store.ResultStore`), so an interrupted
sweep loses only the runs in flight and resumes where it stopped; a run whose worker
process dies is a ``worker_lost`` row (:mod:`.workers`).
"""
import math
import re
import time
import traceback
from collections import deque

import numpy as np

from ..analysis.metrics import LOOPS, tracking_metrics
from ..errors import ConfigError
from ..interrupt import uninterrupted
from ..status import Outcome
from .workers import run_alone, run_pool

#: ``status`` of a run whose inputs were rejected (e.g. a sampled gain that is negative).
INVALID = int(Outcome.INVALID_INPUT)
#: ``status`` of a run that raised an unexpected error.
CRASHED = int(Outcome.CRASHED)
#: ``status`` of a run whose worker process died.
WORKER_LOST = int(Outcome.WORKER_LOST)


def flatten(overrides):
    """``{"a.b": [1, 2]}`` → ``{"a.b[0]": 1, "a.b[1]": 2}``: one column per number."""
    out = {}
    for name, value in overrides.items():
        if isinstance(value, (list, tuple)):
            for i, v in enumerate(value):
                out[f"{name}[{i}]"] = v
        else:
            out[name] = value
    return out


def _metrics(result):
    row = {}
    for rec in tracking_metrics(result):        # the command line's window
        for what in ("rms_error", "max_error", "rms_input"):
            row[f"{what}_{rec['axis']}"] = rec[what]
    for loop, axes in LOOPS:
        rms = [row[f"rms_error_{a}"] for a in axes]
        row[f"{loop}_rms_error"] = math.sqrt(sum(r * r for r in rms))   # of the error norm
        row[f"{loop}_max_error"] = max(row[f"max_error_{a}"] for a in axes)
    return row


def run_vehicle(run):
    """The vehicle of ``run``: its file with the run's ``vehicle.*`` fields set."""
    from ..config import read_toml, resolve_data_file
    from ..scenarios.model import apply_overrides
    from ..vehicle.model import DATA_DIR, load_vehicle, vehicle_from_dict
    extra = run.vehicle_overrides()
    if not extra:
        return load_vehicle(run.vehicle)
    path = resolve_data_file(run.vehicle, DATA_DIR, "vehicle")
    return vehicle_from_dict(apply_overrides(read_toml(path), extra), source=str(path))


def run_one(run):
    """Simulate one :class:`~.spec.Run` and return its row; never raises."""
    from ..scenarios.model import load_scenario
    from ..simulation import simulate
    start = time.perf_counter()
    row = {"run_id": run.run_id, "scenario": run.scenario, **flatten(run.overrides)}
    nan_metrics = {}
    try:
        scenario = load_scenario(run.scenario, run.scenario_overrides())
        result = simulate(scenario, run_vehicle(run), rtol=run.rtol, duration=run.duration)
        row.update(_metrics(result))
        row.update(status=int(result.status), reason="" if result.succeeded else result.message,
                   t_stop=float(result.t_stop), steps=int(result.stats.get("steps", 0)))
    except ConfigError as exc:
        row.update(nan_metrics, status=INVALID, reason=f"invalid input: {exc}", t_stop=0.0,
                   steps=0)
    except Exception as exc:       # a crash is a failed run, not a failed sweep
        last = traceback.format_exception_only(type(exc), exc)[-1].strip()
        row.update(nan_metrics, status=CRASHED, reason=f"error: {last}", t_stop=0.0, steps=0)
    row["outcome"] = Outcome(row["status"]).label      # as metrics.csv names it
    row["wall_time"] = time.perf_counter() - start
    return row


def run_batch(runs):
    """Rows of several runs (one task of the executor, to amortise its overhead)."""
    return [run_one(r) for r in runs]


def batches(runs, size):
    return [runs[i:i + size] for i in range(0, len(runs), size)]


def lost_row(run, why):
    """The row of a run whose process died (``worker_lost``), with ``why``."""
    return {"run_id": run.run_id, "scenario": run.scenario, **flatten(run.overrides),
            "status": WORKER_LOST, "outcome": Outcome.WORKER_LOST.label, "reason": f"{Outcome.WORKER_LOST.message} ({why})",
            "t_stop": 0.0, "steps": 0, "wall_time": 0.0}


#: Address schemes of a Dask scheduler.
SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")


def check_options(jobs, batch, scheduler):
    """Refuse ``jobs`` or ``batch`` below 1 and a ``scheduler`` that is not an address."""
    for name, value in (("jobs", jobs), ("batch", batch)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ConfigError(f"--{name} must be a positive integer, got {value!r}")
    if scheduler is not None and not re.fullmatch(
            rf"(?:{'|'.join(SCHEMES)})://\S+|[\w.-]+:\d+", str(scheduler)):
        raise ConfigError(f"--scheduler must be the address of a Dask scheduler, such as "
                          f"tcp://host:8786, got {scheduler!r}")


def execute(runs, store, *, jobs=2, scheduler=None, batch=2, progress=None,
            flush_rows=50, flush_seconds=10.0):
    """Run ``runs`` not yet in ``store``; store the rows as they finish.

    Holds ``store``'s lock throughout (one sweep per directory). A run whose worker
    process dies is a ``worker_lost`` row; the sweep goes on.

    Parameters
    ----------
    runs : list of Run
    store : ResultStore
    jobs : int
        Local worker processes (ignored with ``scheduler``); 1 runs in this process.
    scheduler : str, optional
        Address of a Dask distributed scheduler (``tcp://host:8786``) to run on.
    batch : int
        Runs per task.
    progress : callable, optional
        Called with each finished row.

    Returns
    -------
    int
        Number of runs executed now.
    """
    check_options(jobs, batch, scheduler)
    with store.lock:
        store.compact()
        done = store.done_ids()
        todo = [r for r in runs if r.run_id not in done]
        buffer, last = [], time.monotonic()

        def collect(rows):
            nonlocal last
            buffer.extend(rows)
            for row in rows:
                if progress is not None:
                    progress(row)
            if len(buffer) >= flush_rows or time.monotonic() - last > flush_seconds:
                store.append(buffer)
                buffer.clear()
                last = time.monotonic()

        try:
            if scheduler is not None:
                _on_dask(todo, scheduler, batch, collect)
            elif jobs <= 1:
                for chunk in batches(todo, batch):
                    collect(run_batch(chunk))
            else:
                _on_processes(todo, jobs, batch, collect)
        finally:
            with uninterrupted():           # a second Ctrl-C waits for the rows to be saved
                store.append(buffer)        # whatever finished, also on interruption
    for path in store.inputs.edited():
        store.warn(f"{path} changed while the sweep ran: its rows may mix both versions, and "
                   f"{store.dir} will not resume; run the sweep again into another --out")
    return len(todo)


def _on_processes(todo, jobs, batch, collect):
    from ..scenarios.model import load_scenario
    from ..precompile import precompile_on, precompile_parts

    def warm_up(pool):
        # a cold start: compile the independent parts on different workers at once
        scenarios = [load_scenario(name) for name in sorted({r.scenario for r in todo})]
        parts = precompile_parts(scenarios)
        if any("control.sample_rate" in r.overrides for r in todo) and "sampled" not in parts:
            parts.append("sampled")
        precompile_on(pool, parts)

    queue = deque(batches(todo, batch))
    while queue:
        lost = run_pool(queue, jobs, run_batch, collect, warm_up)
        warm_up = None
        for run in (r for chunk in lost for r in chunk):    # alone, to find the culprit
            row, why = run_alone(run_one, run)
            collect([row if why is None else lost_row(run, why)])


def _on_dask(todo, scheduler, batch, collect):
    try:
        from distributed import Client, KilledWorker, as_completed
    except ImportError:
        raise ConfigError("--scheduler needs Dask distributed: pip install 'fwmav[dask]'") \
            from None
    try:
        client = Client(scheduler, timeout="20s")
    except OSError as exc:
        raise ConfigError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    try:
        futures = {client.submit(run_batch, chunk, pure=False): chunk
                   for chunk in batches(todo, batch)}
        for future in as_completed(futures):
            try:
                collect(future.result())
            except KilledWorker as exc:     # Dask retried it on other workers, in vain
                collect([lost_row(r, f"Dask: {exc}") for r in futures[future]])
    finally:
        client.close()


def summary(table):
    """Counts per scenario: runs, failures, median and 95th percentile attitude error."""
    if table.empty or "status" not in table:
        return table
    if "attitude_rms_error" not in table:      # no run got as far as its metrics
        table = table.assign(attitude_rms_error=np.nan)
    ok = table["status"] == 0
    grouped = table.assign(ok=ok).groupby("scenario")
    return grouped.agg(runs=("run_id", "size"), failed=("ok", lambda s: int((~s).sum())),
                       attitude_rms_median=("attitude_rms_error", "median"),
                       attitude_rms_p95=("attitude_rms_error",
                                         lambda s: float(np.nanpercentile(s, 95))
                                         if s.notna().any() else float("nan")))
