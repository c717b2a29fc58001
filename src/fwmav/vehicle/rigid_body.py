"""The paper's plant: the rigid body whose torques and forces are the inputs.

He et al. design on an averaged rigid body: the torques ``u_r`` of (5) and the forces
``u_t`` of (63) are the control inputs themselves, whatever makes them. As a plant
component (:class:`fwmav.components.Plant`) it has no states and no parameters, and
applies the inputs that leave the actuators unchanged. A plant that makes its wrench
another way (the wings of a flapping vehicle) takes its place in ``[plant] model``.
"""
from ..components import Plant, compiled
from ..schema.scenario import RigidBodyPlant


@compiled
def applied_wrench(t, x, trig, u):
    """The body torques ``u_r`` (5) and forces ``u_t`` (63) are the applied inputs."""
    return (u[0], u[1], u[2]), (u[3], u[4], u[5])


class RigidBody(Plant):
    """The averaged rigid body of the paper: torques and forces are its inputs (5), (63)."""
    name = "rigid-body"
    Table = RigidBodyPlant
    update = applied_wrench
