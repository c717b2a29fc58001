"""fwmav: simulation and control of flapping-wing micro aerial vehicles."""
__version__ = "0.1.0"

from .simulation import simulate  # noqa: E402,F401
