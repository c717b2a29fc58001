"""gymnasium environments on fwmav's closed loops (needs the ``gym`` extra).

Importing this module registers

- ``fwmav/Hover-v0``: hold the origin from a random offset;
- ``fwmav/Track-v0``: follow the references (78)-(79);

each on the averaged rigid body, the flapping plant or the motor-driven wings
(``plant="rigid"``, ``"flapping"`` or ``"flapping-motor"``)::

    import gymnasium
    import fwmav.envs
    env = gymnasium.make("fwmav/Hover-v0", plant="flapping")

or, without the import, ``gymnasium.make("fwmav.envs:fwmav/Hover-v0")`` (gymnasium imports
the module named before the colon). ``gymnasium.make_vec(ID, num_envs=N,
vectorization_mode="vector_entry_point")`` returns a batch of ``N`` stepped in one compiled
call across the cores (:class:`~.vector.FwmavVectorEnv`). Spaces, rewards, terminations and randomisation:
docs/envs.md; the classes: :class:`~.env.FwmavEnv`, :class:`~.tasks.Reward`,
:class:`~.baseline.ModelBasedPolicy`.
"""
try:
    import gymnasium
except ImportError as exc:          # pragma: no cover - the base install has no gymnasium
    raise ImportError("fwmav.envs needs gymnasium: pip install 'fwmav[gym]'") from exc

from .env import FwmavEnv, make_env
from .policy import load_policy
from .tasks import Reward
from .vector import FwmavVectorEnv

#: The registered ids and the task of each.
IDS = {"fwmav/Hover-v0": "hover", "fwmav/Track-v0": "track"}


def register():
    """Register :data:`IDS` with gymnasium (again if they were removed)."""
    for env_id, task in IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="fwmav.envs.env:FwmavEnv",
                               vector_entry_point="fwmav.envs.vector:FwmavVectorEnv",
                               kwargs={"task": task})


register()

__all__ = ["FwmavEnv", "FwmavVectorEnv", "IDS", "Reward", "load_policy", "make_env", "register"]
