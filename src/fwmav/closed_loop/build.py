"""A run of a scenario on a vehicle: its closed-loop state and parameters, laid out.

:func:`build_run` asks each component of the scenario (attitude and position
controllers, disturbance model, plant, actuators, sensors; :mod:`fwmav.components`) for its values and initial
states, lays them out from their declarations (:mod:`fwmav.components.base`) after the
plant's and packs the loop's own constants (:mod:`.layout`); the :class:`Run` it returns
carries the compiled loop composed for those components (:mod:`.compose`).
"""
import functools
from dataclasses import dataclass

import numpy as np

from ..components import Actuator
from ..components.base import ATOL_PER_RTOL, Context, is_compiled, pack_block, views
from ..components.registry import KINDS, load
from ..disturbances import gust_table
from ..errors import ConfigError
from ..interrupt import compiled_code
from ..references import sinusoid_samples
from .compose import checked, compose
from .faults import call_python
from .layout import (COMPONENTS, P_ACTUATOR, P_ATTITUDE, P_POSITION, P_WORK, PLANT_SIZE,
                     blocks_start, parameter_vector)

STATE_LIMIT = 1e6        # |plant state| beyond which a run is called diverged


PLANT_STATES = ("roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate",
                "x", "y", "z", "vx", "vy", "vz")


@dataclass(frozen=True)
class Run:
    """Everything the integrator needs for one scenario on one vehicle.

    ``state_names`` names every entry of the closed-loop state (the plant's, then each
    component's declared states, ``position.observer[0]``, ``attitude.weights[17]``, …,
    then ``actuator[i]``); ``atol`` is each one's absolute tolerance per unit of rtol;
    ``controller_end`` ends the controllers' states ``x[PLANT_SIZE:controller_end]``.
    """
    scenario: object
    vehicle: object
    p: np.ndarray
    x0: np.ndarray
    t: np.ndarray
    state_names: tuple
    atol: np.ndarray
    controller_end: int

    @property
    def output_names(self):
        """The names of the plant's recorded outputs (``Plant.outputs``), in their order."""
        return tuple(n for n, _ in load(self.scenario.plant_model, "plant").outputs)

    @property
    def loop(self):
        """The compiled closed loop of the scenario's components (:mod:`.compose`)."""
        return compose(*self.scenario.components)

    def states(self, prefix):
        """The indices in ``x`` of the states whose names start with ``prefix``
        (``"attitude.observer"``, ``"attitude."``, ``"actuator"``), as a slice."""
        at = [i for i, n in enumerate(self.state_names) if n.startswith(prefix)]
        if not at or at != list(range(at[0], at[-1] + 1)):
            raise KeyError(f"no contiguous states named {prefix}...: {self.state_names}")
        return slice(at[0], at[-1] + 1)

    def evaluate(self, t, x, dx):
        """The continuous-time loop at ``(t, x)``: ``ẋ`` into ``dx``; returns
        ``(u_cmd, u_applied, D, D̂)``, NaN in ``D̂`` where a controller has no observer."""
        with compiled_code():
            return checked(self.scenario.components, self.loop.evaluate_values, float(t), x,
                           self.p, dx, at=float(t))


_LOOP_AXES = {"position": slice(3, 6), "attitude": slice(0, 3), "disturbance": slice(0, 3),
              "plant": slice(0, 3), "actuator": slice(0, 3), "sensor": slice(0, 3)}


def component_context(scenario, vehicle, kind):
    """The :class:`~fwmav.components.Context` a component of ``kind`` is built with: the
    initial plant state and the reference of its loop at t = 0 (the disturbance model, the
    plant, the actuators and the sensors get the attitude's)."""
    ref, dref, ddref = sinusoid_samples(np.zeros(1), scenario.reference)[:, 0]
    at = _LOOP_AXES[kind]
    return Context(scenario, vehicle, np.array(scenario.initial, dtype=float),
                   (ref[at].copy(), dref[at].copy(), ddref[at].copy()))


def _components(scenario):
    """``(kind, reference, component class, table)`` of each component of ``scenario``, in
    the order of :data:`~fwmav.closed_loop.layout.COMPONENTS`."""
    refs = dict(zip(KINDS, scenario.components))
    tables = {"position": scenario.position, "attitude": scenario.attitude,
              "disturbance": scenario.disturbance_table, "plant": scenario.plant_table,
              "actuator": scenario.actuator_table, "sensor": scenario.sensor_table}
    return [(kind, refs[kind], load(refs[kind], kind), tables[kind]) for kind in COMPONENTS]


def component_values(scenario, vehicle):
    """``{kind: {"component": reference, "parameters": {name: value}}}`` of each component
    of ``scenario`` on ``vehicle``: what its compiled law receives (gains designed in its
    ``values()`` included), as plain lists for ``run.json``; a user's component also with the
    file of its code and that file's SHA-256 (:func:`user_code`)."""
    out = {}
    for kind, reference, component, table in _components(scenario):
        values = component.values(table, component_context(scenario, vehicle, kind))
        out[kind] = {"component": reference,
                     "parameters": {n: np.asarray(values[n], dtype=float).tolist()
                                    for n in component.parameters}}
        code = user_code(kind, reference, component)
        if code is not None:
            out[kind]["file"], out[kind]["sha256"] = code
    return out


def user_code(kind, reference, component):
    """``(file, sha256 of its content)`` of a user's component (not a built-in), or None:
    the code a scenario that names it runs."""
    import hashlib
    import inspect
    from pathlib import Path
    from ..components.registry import BUILT_IN
    if reference in BUILT_IN[kind]:
        return None
    source = inspect.getsourcefile(component)
    if source is None:
        return None
    return source, hashlib.sha256(Path(source).read_bytes()).hexdigest()


def user_files(scenario):
    """``[(file, sha256)]`` of the user's code the components of ``scenario`` run, each once."""
    seen = {}
    for kind, reference, component, _ in _components(scenario):
        code = user_code(kind, reference, component)
        if code is not None:
            seen.setdefault(code[0], code)
    return list(seen.values())


def _blocks(scenario, vehicle, n_gusts):
    """Each component's states and parameters, laid out from its declarations, in the
    order of :data:`~fwmav.closed_loop.layout.COMPONENTS` from the end of the plant state
    (states) and of the gust table (parameters); and ``(component, table, context,
    values)`` of each, by kind."""
    blocks, built, x_at, p_at = {}, {}, PLANT_SIZE, blocks_start(n_gusts)
    for kind, _, component, table in _components(scenario):
        context = component_context(scenario, vehicle, kind)
        values = component.values(table, context)
        block = pack_block(component, values, component.dims(table, context),
                           component.initial(table, context, values), x_at, p_at)
        blocks[kind], built[kind] = block, (component, table, context, values)
        x_at += block.state_size
        p_at += block.header.size + block.data.size
    return blocks, built


def _gusts(scenario):
    extra = scenario.disturbance_extras
    return (gust_table(extra.gust_std, extra.gust_band, extra.gust_components, extra.gust_seed)
            if np.any(extra.gust_std > 0) else None)


def _scratch_at(plant, block, name):
    """Where the plant's scratch ``name`` starts in the scratch of a run, or None if it
    declares none."""
    from ..components.base import block_plan
    slot = next((s for s in block_plan(plant)[0] if s.role == "scratch" and s.name == name),
                None)
    return None if slot is None else int(block.header[slot.slot])


def plant_outputs(plant, block):
    """(offset in the scratch, count) of the outputs ``plant`` records (``Plant.outputs``,
    written into its scratch ``outputs``), or (0, 0)."""
    names = getattr(plant, "outputs", ())
    if not names:
        return 0, 0
    at = _scratch_at(plant, block, "outputs")
    if at is None or plant.scratch["outputs"].shape != len(names):
        raise ConfigError(f"{plant.__name__} declares outputs {[n for n, _ in names]} but no "
                          f"scratch 'outputs' of {len(names)} floats to write them into")
    return at, len(names)


def plant_break(plant, block):
    """(offset in the scratch, 1) of the plant's scratch ``next_break``, where its ``update``
    writes the next instant its right-hand side jumps; (0, 0) if it declares none."""
    at = _scratch_at(plant, block, "next_break")
    return (0, 0) if at is None else (at, 1)


def build_run(scenario, vehicle):
    """Pack parameters and the initial closed-loop state of ``scenario`` on ``vehicle`` (in
    the scenario's ``[environment]``)."""
    from ..vehicle.model import in_environment
    vehicle = in_environment(vehicle, scenario.environment)
    extra = scenario.disturbance_extras
    gusts = _gusts(scenario)
    blocks, built = _blocks(scenario, vehicle, 0 if gusts is None else gusts.shape[0])
    controller_end = PLANT_SIZE + blocks["position"].state_size + blocks["attitude"].state_size
    n = PLANT_SIZE + sum(blocks[k].state_size for k in COMPONENTS)
    p = parameter_vector(
        inertia=vehicle.inertia, mass=vehicle.mass, gravity=vehicle.gravity,
        step_time=extra.step_time, step_size=extra.step_size, gusts=gusts,
        pitch_limit=scenario.pitch_limit, state_limit=STATE_LIMIT,
        position_error_limit=scenario.position_error_limit,
        reference=scenario.reference, disturbance=scenario.disturbance, blocks=blocks,
        plant_outputs=plant_outputs(built["plant"][0], blocks["plant"]),
        plant_break=plant_break(built["plant"][0], blocks["plant"]), states=n)

    x0 = np.zeros(n)
    x0[:PLANT_SIZE] = scenario.initial
    plant, table, context, values = built["plant"]
    shaken = plant.body_start(table, context, values)
    if shaken is not None:
        x0[:PLANT_SIZE] += shaken
    x0[PLANT_SIZE:] = np.concatenate([blocks[k].initial for k in COMPONENTS])
    names = (PLANT_STATES
             + tuple(f"{k}.{name}" for k in COMPONENTS for name in blocks[k].state_names))
    atol = np.concatenate([np.full(PLANT_SIZE, ATOL_PER_RTOL)]
                          + [np.asarray(blocks[k].state_atol, dtype=float) for k in COMPONENTS])
    if blocks["actuator"].state_size:
        _settle_actuators(scenario, built["actuator"], p, x0)
    n_out = int(round(scenario.duration / scenario.output_step))
    t = np.linspace(0.0, n_out * scenario.output_step, n_out + 1)
    return Run(scenario, vehicle, p, x0, t, names, atol, controller_end)


def _settle_actuators(scenario, built, p, x0):
    """The actuators' states at t = 0 for the first command (``Actuator.settle``), if
    their class says where they start once it is known (only actuators with states: the
    first command costs the controllers' compilation)."""
    component, table, context, values = built
    if component.settle.__func__ is Actuator.settle.__func__:
        return
    python = python_controllers(scenario, p)
    if python:
        from types import SimpleNamespace
        from .sampled import python_outputs
        b = SimpleNamespace(x=x0.copy(), dx=np.zeros(x0.size),
                            work=np.empty(max(1, int(p[P_WORK]))))
        python_outputs([(u, build(b), axis, at) for u, build, axis, at in python], 0.0,
                       x0[:PLANT_SIZE].copy(), p)
    with compiled_code():
        u0, _ = checked(scenario.components, compose(*scenario.components).control_values,
                        0.0, x0, x0, p, np.zeros(x0.size), at=0.0)
    settled = component.settle(table, context, values, u0)
    if settled:
        named = views(component, p, int(p[P_ACTUATOR]), x0, np.zeros(x0.size),
                      np.empty(max(1, int(p[P_WORK]))))
        for name, value in settled.items():
            named[name][...] = value


def state_count(scenario, vehicle):
    """Length of the closed-loop state of ``scenario`` on ``vehicle``."""
    blocks, _ = _blocks(scenario, vehicle, 0)
    return PLANT_SIZE + sum(b.state_size for b in blocks.values())


def python_controllers(scenario, p):
    """``(update, views, axis, at)`` of each controller of ``scenario`` written in plain
    Python (:func:`.sampled.run_sampled_python`); ``views(b)`` gives its
    keyword arguments on the arrays ``b.x``, ``b.dx``, ``b.work`` and ``p``. ``update`` is
    the law called through :func:`.faults.call_python`: what it raises or returns amiss is a
    :class:`~fwmav.errors.ComponentError` naming it."""
    out = []
    for kind, slot, axis, at in (("attitude", P_ATTITUDE, 0, 0), ("position", P_POSITION, 3, 6)):
        reference = scenario.components[0 if kind == "attitude" else 1]
        component = load(reference, kind)
        if not is_compiled(component):
            base = int(p[slot])
            out.append((functools.partial(call_python, component.update, kind, reference),
                        lambda b, c=component, base=base: views(c, p, base, b.x, b.dx, b.work),
                        axis, at))
    return out
