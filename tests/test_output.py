"""Run directories: replaced whole, never a mix of two runs, nothing left by a failed write."""
import json
import os

import pytest

from fwmav.errors import ConfigError
from fwmav.output import MANIFEST, check_target, run_directory


def test_a_rerun_replaces_the_directory_whole(tmp_path):
    target = tmp_path / "run"
    with run_directory(target, {"command": "first"}) as d:
        (d / "a.csv").write_text("1")
        (d / "figures").mkdir()
        (d / "figures" / "f.png").write_text("png")
    manifest = json.loads((target / MANIFEST).read_text())
    assert manifest["command"] == "first" and manifest["files"] == ["a.csv", "figures/f.png"]
    assert manifest["fwmav_version"]
    with run_directory(target, {"command": "second"}) as d:
        (d / "b.csv").write_text("2")
    assert sorted(p.name for p in target.iterdir()) == ["b.csv", MANIFEST]   # no mix
    assert [p.name for p in tmp_path.iterdir()] == ["run"]                   # nothing aside


def test_a_failed_write_leaves_neither_the_directory_nor_the_parents_it_made(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with run_directory(tmp_path / "out" / "simulate" / "x", {}) as d:
            (d / "a.csv").write_text("partial")
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_a_directory_with_a_file_fwmav_did_not_list_is_refused(tmp_path):
    target = tmp_path / "run"
    with run_directory(target, {}) as d:
        (d / "a.csv").write_text("1")
    check_target(target)
    (target / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="notes.txt"):
        check_target(target)
    (target / "notes.txt").unlink()
    (target / MANIFEST).write_text("{not json")
    with pytest.raises(ConfigError, match="did not write"):
        check_target(target)


def test_the_leftovers_of_a_killed_command_are_removed_by_the_next_one(tmp_path):
    import subprocess
    import sys
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    target = tmp_path / "run"
    stale = [tmp_path / f".run.{dead}-0123abcd.tmp", tmp_path / f".run.{dead}-0123abcd.old"]
    alive = tmp_path / f".run.{os.getpid()}-89abcdef.tmp"      # a command still running
    other = tmp_path / f".other.{dead}-0123abcd.tmp"           # another directory's
    for d in (*stale, alive, other):
        d.mkdir()
        (d / "timeseries.csv").write_text("t\n")
    with run_directory(target, {"command": "test"}) as tmp:
        (tmp / "a.txt").write_text("a")
    assert not any(d.exists() for d in stale)
    assert alive.is_dir() and other.is_dir() and (target / "a.txt").is_file()


def test_a_path_through_dot_dot_or_a_link_names_the_run_directory_itself(tmp_path):
    base = tmp_path / "base"
    with run_directory(base, {"command": "first"}) as d:
        (d / "a.csv").write_text("1")
    with run_directory(tmp_path / "base" / ".." / "base", {"command": "second"}) as d:
        (d / "b.csv").write_text("2")
    assert sorted(p.name for p in base.iterdir()) == ["b.csv", MANIFEST]
    link = tmp_path / "link"
    link.symlink_to(base)
    with run_directory(link, {"command": "third"}) as d:
        (d / "c.csv").write_text("3")
    assert link.is_symlink() and sorted(p.name for p in link.iterdir()) == ["c.csv", MANIFEST]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base", "link"]      # nothing aside


def test_a_sweep_directory_is_refused_as_a_sweeps_results(tmp_path):
    (tmp_path / "sw").mkdir()
    (tmp_path / "sw" / "sweep.json").write_text("{}")
    with pytest.raises(ConfigError, match="it holds a sweep's results"):
        check_target(tmp_path / "sw")


def test_an_output_name_the_system_refuses_is_one_config_error(tmp_path):
    with pytest.raises(ConfigError, match="output .*aaaa.*: File name too long"):
        check_target(tmp_path / ("a" * 300))
