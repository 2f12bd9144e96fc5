"""An independent numpy reading of a URDF serial chain, for the URDF loader's tests.

The URDF is read with the standard library's ElementTree (not urdfdom, which the code under test
uses), every link is kept as its own rigid body (no lumping of fixed links), and FK, the mass matrix,
the gravity torque and the Lagrangian torque come from textbook formulas: T_child = T_parent *
origin(xyz, rpy) * Rot(axis, q), link Jacobians z_j x (c - o_j) and z_j, M = sum m Jv^T Jv + Jw^T I Jw,
G = -sum m Jv^T g, tau = M qdd + Mdot qd - 1/2 d/dq(qd^T M qd) + G.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
from oracles import homogeneous, rpy


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text if text is not None else default).split()])


def _origin(element: ET.Element | None) -> np.ndarray:
    if element is None:
        return np.eye(4)
    xyz = _floats(element.get("xyz"), "0 0 0")
    r, p, y = _floats(element.get("rpy"), "0 0 0")
    return homogeneous(R=rpy(r, p, y), p=xyz)


def axis_rotation(axis: np.ndarray, q: float) -> np.ndarray:
    """Rodrigues: rotation by q about the unit vector axis (4x4)."""
    k = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return homogeneous(R=np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * K @ K)


@dataclass
class Body:
    """One URDF link: mass, inertial frame in the link frame, inertia about the com in that frame."""

    name: str
    mass: float
    inertial: np.ndarray
    inertia: np.ndarray
    joints_above: list[int] = field(default_factory=list)  # moving-joint indices that move it


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    limit: dict
    damping: float


class UrdfChainOracle:
    """The chain base_link -> tip_link of a URDF, read with ElementTree."""

    def __init__(self, xml_text: str, base_link: str, tip_link: str):
        root = ET.fromstring(xml_text)
        self.links: dict[str, ET.Element] = {e.get("name"): e for e in root.findall("link")}
        self.joints: dict[str, _Joint] = {}
        self.child_joint: dict[str, _Joint] = {}
        for e in root.findall("joint"):
            lim = e.find("limit")
            dyn = e.find("dynamics")
            j = _Joint(
                name=e.get("name"),
                kind=e.get("type"),
                parent=e.find("parent").get("link"),
                child=e.find("child").get("link"),
                origin=_origin(e.find("origin")),
                axis=_floats(e.find("axis").get("xyz") if e.find("axis") is not None else None, "1 0 0"),
                limit={k: float(v) for k, v in (lim.attrib.items() if lim is not None else [])},
                damping=float(dyn.get("damping", 0.0)) if dyn is not None else 0.0,
            )
            self.joints[j.name] = j
            self.child_joint[j.child] = j
        # chain: walk up from the tip
        chain = []
        link = tip_link
        while link != base_link:
            j = self.child_joint[link]
            chain.append(j)
            link = j.parent
        self.chain = list(reversed(chain))
        self.moving = [j for j in self.chain if j.kind in ("revolute", "continuous")]
        self.n = len(self.moving)
        self.base_link, self.tip_link = base_link, tip_link

    # -- poses ---------------------------------------------------------------------------------
    def _joint_transform(self, j: _Joint, q: np.ndarray) -> np.ndarray:
        T = j.origin
        if j.kind in ("revolute", "continuous"):
            T = T @ axis_rotation(j.axis, q[self.moving.index(j)])
        return T

    def link_poses(self, q) -> dict[str, np.ndarray]:
        """4x4 pose in the base_link frame of every link moved by the chain's joints: the chain and
        everything attached below it through fixed joints (links behind off-chain moving joints are
        left out)."""
        q = np.asarray(q, dtype=float)
        poses = {self.base_link: np.eye(4)}
        for j in self.chain:
            poses[j.child] = poses[j.parent] @ self._joint_transform(j, q)
        changed = True
        while changed:  # fixed attachments off the chain
            changed = False
            for j in self.joints.values():
                if j.kind == "fixed" and j.parent in poses and j.child not in poses:
                    poses[j.child] = poses[j.parent] @ j.origin
                    changed = True
        return poses

    def fk(self, q) -> np.ndarray:
        return self.link_poses(q)[self.tip_link]

    def joint_frames(self, q) -> list[np.ndarray]:
        """Pose of each moving joint's child link (= joint frame rotated by q)."""
        poses = self.link_poses(q)
        return [poses[j.child] for j in self.moving]

    # -- bodies --------------------------------------------------------------------------------
    def bodies(self) -> list[Body]:
        """Every link that moves with a joint of the chain, each with its own <inertial>."""
        poses = self.link_poses(np.zeros(self.n))
        # which moving joints are above each link: follow parents up to the base
        out = []
        for name in poses:
            if name == self.base_link:
                continue
            above, link = [], name
            while link != self.base_link:
                j = self.child_joint[link]
                if j in self.moving:
                    above.append(self.moving.index(j))
                link = j.parent
            if not above:
                continue  # fixed to the base (cannot happen below base_link, kept for clarity)
            e = self.links[name].find("inertial")
            if e is None:
                continue
            m = float(e.find("mass").get("value"))
            a = {k: float(v) for k, v in e.find("inertia").attrib.items()}
            xy, xz, yz = a.get("ixy", 0.0), a.get("ixz", 0.0), a.get("iyz", 0.0)
            Ic = np.array([[a["ixx"], xy, xz], [xy, a["iyy"], yz], [xz, yz, a["izz"]]])
            out.append(Body(name, m, _origin(e.find("origin")), Ic, sorted(above)))
        return out

    # -- dynamics ------------------------------------------------------------------------------
    def _body_jacobians(self, q):
        poses = self.link_poses(q)
        frames = self.joint_frames(q)
        out = []
        for b in self.bodies():
            F = poses[b.name] @ b.inertial
            c = F[:3, 3]
            Jv = np.zeros((3, self.n))
            Jw = np.zeros((3, self.n))
            for j in b.joints_above:
                z = frames[j][:3, :3] @ (self.moving[j].axis / np.linalg.norm(self.moving[j].axis))
                o = frames[j][:3, 3]
                Jv[:, j] = np.cross(z, c - o)
                Jw[:, j] = z
            out.append((b, Jv, Jw, F[:3, :3]))
        return out

    def mass_matrix(self, q) -> np.ndarray:
        M = np.zeros((self.n, self.n))
        for b, Jv, Jw, R in self._body_jacobians(q):
            M += b.mass * Jv.T @ Jv + Jw.T @ (R @ b.inertia @ R.T) @ Jw
        return M

    def gravity_torque(self, q, g=(0.0, 0.0, -9.81)) -> np.ndarray:
        G = np.zeros(self.n)
        for b, Jv, _, _ in self._body_jacobians(q):
            G -= b.mass * Jv.T @ np.asarray(g)
        return G

    def lagrange_torque(self, q, qd, qdd, g=(0.0, 0.0, -9.81), h=1e-6) -> np.ndarray:
        q, qd, qdd = (np.asarray(v, dtype=float) for v in (q, qd, qdd))
        M = self.mass_matrix(q)
        Mdot = (self.mass_matrix(q + h * qd) - self.mass_matrix(q - h * qd)) / (2 * h)
        dT = np.zeros(self.n)
        for k in range(self.n):
            e = np.zeros(self.n)
            e[k] = h
            dT[k] = 0.5 * qd @ ((self.mass_matrix(q + e) - self.mass_matrix(q - e)) / (2 * h)) @ qd
        return M @ qdd + Mdot @ qd - dT + self.gravity_torque(q, g)


def ur5_standard_dh_fk(q) -> np.ndarray:
    """UR5 forward kinematics from Universal Robots' published standard D-H parameters
    (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823,
    alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)): base frame to flange frame."""
    d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
    a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]
    alpha = [math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0]
    T = np.eye(4)
    for i in range(6):
        ct, st = math.cos(q[i]), math.sin(q[i])
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        T = T @ np.array(
            [
                [ct, -st * ca, st * sa, a[i] * ct],
                [st, ct * ca, -ct * sa, a[i] * st],
                [0.0, sa, ca, d[i]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return T
