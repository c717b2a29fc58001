"""Where fwmav keeps compiled code: one directory per version of its sources.

numba's on-disk cache checks only the file of the function it caches, not the files of
the functions that function calls (or inlines) nor the constants it reads from other
modules: after fwmav's own code changes, a cached function could run stale code. So
fwmav points numba's cache (``NUMBA_CACHE_DIR``) at a directory named after a hash of
all of its sources, ``~/.cache/fwmav/<hash>/numba`` (``$FWMAV_CACHE_DIR`` instead of
``~/.cache/fwmav``): a changed source gives a new, empty cache, which numba fills once.
The loops composed for each set of components (:mod:`fwmav.closed_loop.compose`) live
beside it, in ``<hash>/loops``, and results that are costly to find and depend only on a
vehicle's data (a flapping vehicle's identified allocation, :func:`stored`) in
``<hash>/results``. Directories of other versions left unused for
:data:`KEEP_DAYS` days are removed. A ``NUMBA_CACHE_DIR`` set by the user is respected.
"""
import functools
import hashlib
import importlib.util
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
KEEP_DAYS = 7


@functools.cache
def source_digest():
    """SHA-256 (hex) of every ``.py`` file of the fwmav package, with its relative path."""
    h = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py")):
        h.update(path.relative_to(PACKAGE).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _writable(path):
    try:
        path.mkdir(parents=True, exist_ok=True)
        return os.access(path, os.W_OK)
    except OSError:
        return False


@functools.cache
def root():
    """``$FWMAV_CACHE_DIR``, else ``$XDG_CACHE_HOME/fwmav`` (``~/.cache/fwmav``); a
    temporary directory if that cannot be written."""
    base = os.environ.get("FWMAV_CACHE_DIR")
    if not base:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "fwmav"
    path = Path(base)
    if not _writable(path):
        path = Path(tempfile.gettempdir()) / f"fwmav-{os.getuid()}"
        path.mkdir(parents=True, exist_ok=True)
    return path


@functools.cache
def directory():
    """This version's directory, stamped as used (see :func:`prune`)."""
    path = root() / source_digest()[:16]
    new = not path.exists()
    path.mkdir(parents=True, exist_ok=True)
    try:
        (path / ".used").touch()
    except OSError:
        pass
    if new:
        prune()
    return path


def prune(now=None):
    """Remove the directories of other versions unused for :data:`KEEP_DAYS` days."""
    now = time.time() if now is None else now
    current = root() / source_digest()[:16]
    for other in root().iterdir():
        if other == current or not other.is_dir() or not (other / ".used").exists():
            continue
        try:
            if now - (other / ".used").stat().st_mtime > KEEP_DAYS * 86400:
                shutil.rmtree(other, ignore_errors=True)
        except OSError:
            pass


#: True once :func:`configure_numba` has chosen numba's cache directory (False: the
#: user's ``NUMBA_CACHE_DIR`` is used).
configured = False


#: What unpickling a damaged cache file raises (a truncated or overwritten .nbi or .nbc).
UNREADABLE = (EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError,
              ImportError, __import__("pickle").UnpicklingError)


def _healing(load_overload):
    """numba's ``Cache.load_overload`` that takes an unreadable cache entry for a miss: the
    entry's index is removed (the function is compiled again and saved anew) and one
    warning line says so."""
    @functools.wraps(load_overload)
    def load(self, sig, target_context):
        try:
            return load_overload(self, sig, target_context)
        except UNREADABLE as exc:
            index = Path(self._cache_file._index_path)
            try:
                index.unlink(missing_ok=True)
            except OSError:
                pass
            name = getattr(self._py_func, "__qualname__", self._name)
            print(f"fwmav: warning: the cached compiled code of {name} could not be read "
                  f"({type(exc).__name__}); it is compiled again ({index.parent})",
                  file=sys.stderr)
            return None
    load.fwmav_heals = True
    return load


def heal_unreadable_cache(caching):
    """Make numba's caching module ``caching`` take an unreadable cache entry for a miss
    (:func:`_healing`), once."""
    if not getattr(caching.Cache.load_overload, "fwmav_heals", False):
        caching.Cache.load_overload = _healing(caching.Cache.load_overload)


class _AfterNumbaCaching:
    """A finder that applies :func:`heal_unreadable_cache` as numba loads its caching module
    (so that importing fwmav does not import numba)."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name != "numba.core.caching":
            return None
        sys.meta_path.remove(_AfterNumbaCaching)
        try:
            spec = importlib.util.find_spec(name)
        finally:
            sys.meta_path.insert(0, _AfterNumbaCaching)
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module

        def exec_and_heal(module):
            exec_module(module)
            heal_unreadable_cache(module)
        spec.loader.exec_module = exec_and_heal
        return spec


def configure_numba():
    """Point numba's cache at this version's directory, unless the user chose one; and let
    it recompile what it cannot read there (:func:`heal_unreadable_cache`)."""
    global configured
    if "numba.core.caching" in sys.modules:
        heal_unreadable_cache(sys.modules["numba.core.caching"])
    elif _AfterNumbaCaching not in sys.meta_path:
        sys.meta_path.insert(0, _AfterNumbaCaching)
    if os.environ.get("NUMBA_CACHE_DIR") and not configured:
        return
    target = str(directory() / "numba")
    configured = True
    os.environ["NUMBA_CACHE_DIR"] = target          # for numba imported later, and children
    if "numba" in sys.modules:                      # numba imported first: its config too
        from numba.core import config
        config.CACHE_DIR = target


def stored(cls, key, compute):
    """The instance of the dataclass ``cls`` that ``compute()`` returns for ``key`` (text that
    determines it, e.g. a vehicle's data), kept in ``<hash>/results`` so that later processes
    read it instead of computing it again; its fields must be numbers or arrays. A file that
    cannot be read is computed again and replaced; one that cannot be written is skipped."""
    import dataclasses
    import zipfile

    import numpy as np
    name = hashlib.sha256(f"{cls.__module__}.{cls.__qualname__}\n{key}".encode()).hexdigest()
    path = directory() / "results" / f"{cls.__name__}-{name[:24]}.npz"
    fields = [f.name for f in dataclasses.fields(cls)]
    try:
        with np.load(path, allow_pickle=False) as data:
            values = {n: data[n] for n in fields}
        return cls(**{n: v.item() if v.ndim == 0 else v for n, v in values.items()})
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        pass
    result = compute()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(exist_ok=True)
        with open(tmp, "wb") as f:
            np.savez(f, **{n: np.asarray(getattr(result, n)) for n in fields})
        os.replace(tmp, path)
    except OSError:
        tmp.unlink(missing_ok=True)
    return result
