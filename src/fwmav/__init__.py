"""fwmav: simulation and control of flapping-wing micro aerial vehicles.

The controllers, observers and simulations of He, Yan, Sun and Chen, "Adaptive
Neural Network Control of a Flapping Wing Micro Aerial Vehicle With Disturbance
Observer", IEEE Trans. Cybernetics 47(10), 2017.

>>> import fwmav
>>> result = fwmav.simulate("paper-model-based", params={"attitude.K1": 300.0})  # doctest: +SKIP
>>> fwmav.load("out/simulate/paper-model-based-hummingbird-robot")               # doctest: +SKIP
"""
__all__ = ["simulate", "reproduce", "check", "sweep", "load", "load_scenario", "load_vehicle",
           "__version__"]

from . import cache as _cache

_cache.configure_numba()     # before any compiled function of fwmav is defined (fwmav.cache)


def _version():
    """The installed distribution's version (pyproject.toml), read from its metadata."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("fwmav")
    except PackageNotFoundError:     # run from a source tree that is not installed
        return "0+unknown"


def __getattr__(name):
    if name == "__version__":
        return _version()
    # Imported lazily: the compiled core loads (or compiles) on first use only.
    if name in ("simulate", "reproduce", "check", "sweep"):
        from . import api
        return getattr(api, name)
    if name == "load":
        from .output import load
        return load
    if name == "load_scenario":
        from .scenarios.model import load_scenario
        return load_scenario
    if name == "load_vehicle":
        from .vehicle.model import load_vehicle
        return load_vehicle
    raise AttributeError(f"module 'fwmav' has no attribute {name!r}")
