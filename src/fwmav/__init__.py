"""fwmav: simulation and control of flapping-wing micro aerial vehicles.

The controllers, observers and simulations of He, Yan, Sun and Chen, "Adaptive
Neural Network Control of a Flapping Wing Micro Aerial Vehicle With Disturbance
Observer", IEEE Trans. Cybernetics 47(10), 2017.

>>> import fwmav
>>> result = fwmav.simulate("paper-model-based", "hummingbird-robot")  # doctest: +SKIP
"""
__version__ = "0.1.0"
__all__ = ["simulate", "load_scenario", "load_vehicle"]


def __getattr__(name):
    # Imported lazily: the compiled core loads (or compiles) on first use only.
    if name == "simulate":
        from .simulation import simulate
        return simulate
    if name == "load_scenario":
        from .scenarios.model import load_scenario
        return load_scenario
    if name == "load_vehicle":
        from .vehicle.model import load_vehicle
        return load_vehicle
    raise AttributeError(f"module 'fwmav' has no attribute {name!r}")
