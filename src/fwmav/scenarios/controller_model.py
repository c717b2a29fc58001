"""What the controllers know of the vehicle: its model inertia, ``I_0`` and the observer's ``ε``.

Plain functions of a :class:`~fwmav.scenarios.model.Scenario` and a
:class:`~fwmav.vehicle.model.Vehicle`, shared by the simulation and the stability
checker (:mod:`fwmav.analysis.stability`); nothing here is compiled.
"""
import numpy as np


def controller_inertia(scenario, vehicle):
    """The controllers' model of ``I_p``: the vehicle's, changed by ``[model_error]``."""
    return scenario.model_error.inertia(vehicle.inertia)


def nominal_inertia(scenario, vehicle):
    """The inertia ``I_0`` of the NN controllers' nominal model ``M_0 = Tᵀ I_0 T``.

    ``"true"`` and ``"principal"`` refer to the controllers' model of the vehicle
    (:func:`controller_inertia`), which is the vehicle itself without model error.
    """
    if isinstance(scenario.nominal_inertia, str):
        model = controller_inertia(scenario, vehicle)
        i0 = model if scenario.nominal_inertia == "true" else np.diag(np.diag(model))
    else:
        i0 = scenario.nominal_inertia
    return scenario.nominal_inertia_scale * i0


def high_gain_epsilon(scenario, vehicle):
    """``ε`` of (42)–(43); ``"auto"`` is ``0.1 λ̄_1 λ_min(I_0) / λ_max(K_2)`` (docs/paper-notes.md)."""
    if scenario.hgo_epsilon != "auto":
        return float(scenario.hgo_epsilon)
    i0 = nominal_inertia(scenario, vehicle)
    k2 = scenario.attitude_gains["K2"]
    return 0.1 * scenario.hgo_lambda * np.linalg.eigvalsh(i0).min() / np.linalg.eigvalsh(k2).max()
