"""A sweep under faults: kill -9, a dead worker, Ctrl-C, and bad options of the command."""
import multiprocessing
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import psutil
import pytest

import fwmav
from fwmav.cli import main
from fwmav.status import Outcome
from fwmav.sweep.lock import DirectoryLock
from fwmav.sweep.runner import execute
from fwmav.sweep.spec import Run
from fwmav.sweep.store import ResultStore

pytestmark = pytest.mark.skipif(os.name != "posix", reason="signals and process groups")

SRC = str(Path(fwmav.__file__).parents[1])


@dataclass(frozen=True)
class KillerRun(Run):
    """A run whose execution kills the process it runs in (unless that is ``spare``)."""
    spare: int = 0

    def scenario_overrides(self):
        if os.getpid() != self.spare:
            os.kill(os.getpid(), signal.SIGKILL)
        return super().scenario_overrides()


def runs(n, killer=None):
    return [KillerRun(i, "paper-model-based", "hummingbird-robot", {}, 0.05, None,
                      spare=os.getpid()) if i == killer else
            Run(i, "paper-model-based", "hummingbird-robot", {}, 0.05, None) for i in range(n)]


def test_a_run_that_kills_its_worker_is_a_worker_lost_row_and_the_sweep_goes_on(tmp_path):
    store = ResultStore(tmp_path, "fp", 6)
    assert execute(runs(6, killer=1), store, jobs=2, batch=2) == 6
    table = store.consolidate()
    assert list(table["run_id"]) == list(range(6))
    lost = table.set_index("run_id").loc[1]
    assert lost["status"] == Outcome.WORKER_LOST and "SIGKILL" in lost["reason"]
    assert set(table.loc[table["run_id"] != 1, "status"]) == {0}


def spec_file(tmp_path, n, duration):
    spec = tmp_path / "spec.toml"
    values = ", ".join(f"{0.9 + 0.2 * i / n:.4f}" for i in range(n))
    spec.write_text(f'[sweep]\nscenarios = ["paper-model-based"]\nmode = "grid"\n'
                    f'duration = {duration}\n'
                    f'[parameters."model_error.mass_scale"]\nvalues = [{values}]\n')
    return spec


def start_sweep(spec, out, jobs=2, stderr=subprocess.PIPE):
    """``fwmav sweep`` in a process group of its own (as a shell would start it)."""
    return subprocess.Popen([sys.executable, "-m", "fwmav.cli", "sweep", str(spec), "--out",
                             str(out), "--jobs", str(jobs), "--batch", "1"],
                            env={**os.environ, "PYTHONPATH": SRC}, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=stderr, text=True)


def workers_of(proc, jobs=2, timeout=60.0):
    """The worker processes of a running sweep, once they are all there."""
    parent = psutil.Process(proc.pid)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        children = parent.children(recursive=True)
        if len(children) >= jobs:
            return children
        assert proc.poll() is None, "the sweep ended before its workers started"
        time.sleep(0.05)
    raise AssertionError("the sweep started no workers")


def alive(processes):
    out = []
    for p in processes:
        try:
            if p.status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def gone_within(processes, seconds):
    deadline = time.monotonic() + seconds
    while alive(processes) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = alive(processes)
    for p in left:              # do not leave them behind when the test fails
        p.kill()
    return not left


def test_the_workers_of_a_sweep_killed_with_sigkill_end_within_seconds(tmp_path):
    proc = start_sweep(spec_file(tmp_path, 100, 4.0), tmp_path / "out", stderr=subprocess.DEVNULL)
    workers = workers_of(proc)
    time.sleep(0.5)
    proc.kill()
    proc.wait()
    assert gone_within(workers, 5.0), [p.pid for p in alive(workers)]


WATCHED_CHILD = textwrap.dedent("""
    import multiprocessing, os, sys, time
    from fwmav.sweep.workers import watch_parent

    def child(parent):
        watch_parent(parent, interval=0.1)
        time.sleep(60)

    if __name__ == "__main__":
        p = multiprocessing.Process(target=child, args=(os.getpid(),))
        p.start()
        print(p.pid, flush=True)
        time.sleep(60)
""")


def test_without_the_kernels_help_a_worker_still_ends_when_its_parent_dies(tmp_path):
    script = tmp_path / "watched.py"
    script.write_text(WATCHED_CHILD)
    proc = subprocess.Popen([sys.executable, str(script)], env={**os.environ, "PYTHONPATH": SRC},
                            stdout=subprocess.PIPE, text=True)
    child = psutil.Process(int(proc.stdout.readline()))
    proc.kill()
    proc.wait()
    assert gone_within([child], 3.0)


def rows_reported(err, total):
    """The last count of finished runs on the progress bar."""
    counts = re.findall(rf"(\d+)/{total} ", err)
    return int(counts[-1]) if counts else 0


def test_ctrl_c_keeps_every_finished_row_exits_130_and_the_resume_completes(tmp_path):
    spec, out = spec_file(tmp_path, 40, 3.0), tmp_path / "out"
    proc = start_sweep(spec, out)
    err = []
    reader = threading.Thread(target=lambda: err.extend(iter(proc.stderr.readline, "")))
    reader.start()
    workers = workers_of(proc)
    deadline = time.monotonic() + 60
    while rows_reported("".join(err), 40) < 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)          # what Ctrl-C in a terminal sends
    proc.wait(timeout=30)
    reader.join()
    err = "".join(err)
    assert proc.returncode == 130 and err.rstrip().endswith("fwmav: interrupted")
    assert "Traceback" not in err
    assert gone_within(workers, 5.0)
    assert not list((out / "parts").glob(".*tmp"))
    table = pd.concat([pd.read_parquet(p) for p in (out / "parts").glob("part-*.parquet")])
    assert 2 <= len(table) == rows_reported(err, 40) < 40 and table["run_id"].is_unique
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    table = pd.read_parquet(out / "results.parquet")
    assert list(table["run_id"]) == list(range(40)) and set(table["status"]) == {0}


def test_an_interrupted_sweep_stops_its_workers_and_releases_its_directory(tmp_path):
    store = ResultStore(tmp_path, "fp", 8)
    seen = []

    def interrupt_after_two(row):
        seen.append(row["run_id"])
        if len(seen) == 2:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        execute(runs(8), store, jobs=2, batch=1, progress=interrupt_after_two)
    assert multiprocessing.active_children() == []
    assert store.done_ids() == set(seen)
    with DirectoryLock(tmp_path):
        pass


def test_a_second_ctrl_c_while_the_finished_rows_are_saved_waits_for_the_save(tmp_path):
    store = ResultStore(tmp_path, "fp", 4)
    save = store.append

    def save_interrupted(rows):
        os.kill(os.getpid(), signal.SIGINT)     # the second Ctrl-C, in the middle of the save
        time.sleep(0.05)
        save(rows)
    store.append = save_interrupted

    def interrupt_at_run_1(row):
        if row["run_id"] == 1:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        execute(runs(4), store, jobs=1, batch=1, progress=interrupt_at_run_1)
    assert store.done_ids() == {0, 1}


@pytest.mark.parametrize("option", [["--batch", "0"], ["--batch", "-1"], ["--jobs", "0"],
                                    ["--scheduler", "notaurl"]])
def test_a_bad_option_of_the_sweep_command_is_one_message_and_exit_2(tmp_path, option,
                                                                     capsys):
    spec = spec_file(tmp_path, 2, 0.05)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), *option]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fwmav: error: --") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()
