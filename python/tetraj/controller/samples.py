"""The points an export sends: the plan sampled by the core at the export's period, with joint names."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from ..config.urdf import _load_urdf_chain


def joint_names(problem: object) -> list[str]:
    """The joint names of the exports: ``robot.joint_names``, else the URDF's, else joint1 ... jointN.

    For a URDF robot a given ``robot.joint_names`` must be the URDF's joints in their order (a
    controller knows its joints by those names); otherwise ``tetraj.InputError`` naming both lists.
    """
    robot = problem.config["robot"]
    given = robot.get("joint_names")
    if "urdf" in robot:
        urdf = list(_load_urdf_chain(robot).joint_names)
        if given is not None and list(given) != urdf:
            raise _core.InputError(
                f"robot.joint_names: {list(given)} do not match the URDF's joints {urdf} (in chain order); "
                "remove robot.joint_names or give the URDF's names"
            )
        return urdf
    if given is not None:
        return list(given)
    return [f"joint{j + 1}" for j in range(problem.dof)]


@dataclass(frozen=True)
class Points:
    """The exported points, samples x joints.

    Attributes
    ----------
    t : numpy.ndarray (K,)
        Time from the start [s]: k T for a uniform grid (URScript, stream: the last point, q(t_f), one
        period after the last grid point before t_f, the motion at rest there); k T and t_f for ROS 2.
    q, qd, qdd : numpy.ndarray (K, n)
        Joint positions [rad], speeds [rad/s], accelerations [rad/s^2] from ``Problem.sample``.
    tool_position : numpy.ndarray (K, 3)
        The tool point by the core's forward kinematics [m].
    names : list of str
        Joint names.
    period : float
        The sample period T [s].
    t_f : float
        The plan's total time [s].
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tool_position: np.ndarray
    names: list
    period: float
    t_f: float


def sample_points(problem: object, x: np.ndarray, period: float, uniform: bool) -> Points:
    """The plan ``x`` sampled at ``period`` by ``Problem.sample`` (direct mode: IK at every sample)."""
    x = [float(v) for v in x]
    _core.trajectory_samples(x[0], period, "--rate")  # the core's bound on the number of samples
    tr = problem.sample(*x, dt=period, mode="direct")
    t = np.array(tr.t, dtype=float)
    if uniform and len(t) > 1:
        t[-1] = (len(t) - 1) * period  # q(t_f) held: sent on the grid (the motion is at rest at t_f)
    return Points(
        t=t,
        q=tr.q,
        qd=tr.qd,
        qdd=tr.qdd,
        tool_position=tr.tool_position,
        names=joint_names(problem),
        period=period,
        t_f=x[0],
    )


def tool_quaternions(problem: object, q: np.ndarray) -> np.ndarray:
    """The tool orientation of each row of ``q`` by the core's forward kinematics, as unit quaternions
    (w, x, y, z), w >= 0, shape (K, 4)."""
    solver = _core.RobotSolver(problem.robot)
    out = np.empty((len(q), 4))
    for k, row in enumerate(q):
        out[k] = _quaternion(np.asarray(solver.fk(row).R, dtype=float))
    return out


def _quaternion(R: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method)."""
    trace = np.trace(R)
    i = int(np.argmax([trace, R[0, 0], R[1, 1], R[2, 2]]))
    if i == 0:
        w = 0.5 * np.sqrt(1.0 + trace)
        v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (4.0 * w)
        out = np.array([w, *v])
    else:
        a, b, c = (i - 1, i % 3, (i + 1) % 3)
        r = 0.5 * np.sqrt(1.0 + R[a, a] - R[b, b] - R[c, c])
        out = np.empty(4)
        out[1 + a] = r
        out[0] = (R[c, b] - R[b, c]) / (4.0 * r)
        out[1 + b] = (R[b, a] + R[a, b]) / (4.0 * r)
        out[1 + c] = (R[c, a] + R[a, c]) / (4.0 * r)
    return out if out[0] >= 0 else -out
