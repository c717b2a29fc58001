"""Compiled code is cached per version of fwmav's sources, and old versions are removed."""
import os
import shutil
import subprocess
import sys
import time

import pytest

from fwmav import cache


def test_numba_caches_into_the_directory_of_this_version_of_the_sources():
    from numba.core import config
    assert os.environ["NUMBA_CACHE_DIR"] == config.CACHE_DIR
    assert cache.directory().name == cache.source_digest()[:16]
    if cache.configured:                    # not when the user set NUMBA_CACHE_DIR
        assert config.CACHE_DIR == str(cache.directory() / "numba")


def test_an_edited_source_gets_another_directory(tmp_path):
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import fwmav.cache as c; "
            "print(c.directory())")
    src = tmp_path / "src"
    shutil.copytree(cache.PACKAGE, src / "fwmav",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "FWMAV_CACHE_DIR": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)

    def run():
        return subprocess.run([sys.executable, "-c", code, str(src)], env=env,
                              capture_output=True, text=True, check=True).stdout.strip()
    first = run()
    (src / "fwmav" / "status.py").write_text((src / "fwmav" / "status.py").read_text() + "\n#\n")
    second = run()
    assert first != second and str(tmp_path / "cache") in first


def test_directories_of_other_versions_unused_for_a_week_are_removed(tmp_path, monkeypatch):
    monkeypatch.setattr(cache, "root", lambda: tmp_path)
    monkeypatch.setattr(cache, "source_digest", lambda: "a" * 64)
    old, recent = tmp_path / ("b" * 16), tmp_path / ("c" * 16)
    for d in (old, recent):
        d.mkdir()
        (d / ".used").touch()
    week = cache.KEEP_DAYS * 86400
    os.utime(old / ".used", (time.time() - week - 10, time.time() - week - 10))
    cache.prune()
    assert not old.exists() and recent.exists()


def test_a_stored_result_is_read_back_exactly_and_a_corrupt_file_is_computed_again(
        tmp_path, monkeypatch):
    import dataclasses

    import numpy as np
    monkeypatch.setattr(cache, "directory", lambda: tmp_path)

    @dataclasses.dataclass(frozen=True)
    class Found:
        value: float
        count: int
        rows: np.ndarray
    calls = []

    def compute():
        calls.append(1)
        return Found(0.1 + 0.2, 7, np.array([[1 / 3, np.pi], [np.e, -0.0]]))
    first = cache.stored(Found, "key", compute)
    again = cache.stored(Found, "key", compute)
    assert len(calls) == 1 and again.value == first.value and type(again.count) is int
    assert np.array_equal(again.rows, first.rows) and again.rows.dtype == np.float64
    cache.stored(Found, "another key", compute)
    assert len(calls) == 2
    assert len(list((tmp_path / "results").glob("Found-*.npz"))) == 2
    for p in (tmp_path / "results").iterdir():
        p.write_bytes(b"not a zip file")
    assert cache.stored(Found, "key", compute).value == first.value and len(calls) == 3
    assert cache.stored(Found, "key", compute).count == 7 and len(calls) == 3  # rewritten


def test_a_flapping_vehicle_s_allocation_is_the_same_computed_or_read_back(tmp_path,
                                                                          monkeypatch):
    import numpy as np

    from fwmav.vehicle.flapping import allocation
    from fwmav.vehicle.model import load_vehicle
    monkeypatch.setattr(cache, "directory", lambda: tmp_path)
    vehicle = load_vehicle("flapping-hummingbird")
    computed = allocation.identify(vehicle)
    monkeypatch.setattr(allocation, "_identify", None)          # must not be called again
    read = allocation.identify(vehicle)
    assert read.hover_amplitude == computed.hover_amplitude
    assert np.array_equal(read.sensitivity, computed.sensitivity)
    assert np.array_equal(read.hover_wrench, computed.hover_wrench)


PROBE = """
import numpy as np
from fwmav.vehicle.kinematics import euler_rate_matrix
print(repr(euler_rate_matrix(np.array([0.1, 0.2, 0.3]))[1, 2]))
"""


@pytest.mark.parametrize("suffix", [".nbi", ".nbc"])
def test_an_unreadable_cached_function_is_compiled_again_with_one_warning(tmp_path, suffix):
    env = {**os.environ, "FWMAV_CACHE_DIR": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)

    def probe():
        done = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        return done.stdout.strip(), done.stderr.strip().splitlines()

    value, err = probe()
    damaged = list(tmp_path.rglob(f"kinematics.euler_rate_matrix-*{suffix}"))
    assert damaged and not err
    for path in damaged:                              # truncated, as by a full disk or kill -9
        path.write_bytes(path.read_bytes()[:20])
    again, err = probe()
    assert again == value
    assert len(err) == 1 and err[0].startswith("fwmav: warning: the cached compiled code of "
                                               "euler_rate_matrix could not be read")
    assert probe() == (value, [])                     # healed: read from the cache again
