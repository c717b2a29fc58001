"""The flapping-wing model: prescribed wing kinematics, quasi-steady blade-element
aerodynamics, the reaction of the wings' motion and the wrench on the body
(docs/flapping-model.md).

- :mod:`.layout` the geometry and wingbeat arrays and their packers;
- :mod:`.kinematics` φ(t), ψ(t); :mod:`.frames` the wing's axes;
- :mod:`.aerodynamics` and :mod:`.inertia` one wing's wrench; :mod:`.wrench` both wings';
- :mod:`.reference` the same physics in plain NumPy, by quadrature over the span;
- :mod:`.tethered` the body held fixed; :mod:`.allocation` hover and the control sensitivities;
- :mod:`.dynamics` the stroke driven by its motor, the rotation passive between its stops.
"""
