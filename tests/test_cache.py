"""Compiled code is cached per version of fwmav's sources, and old versions are removed."""
import os
import shutil
import subprocess
import sys
import time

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
