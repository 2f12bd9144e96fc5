"""Independent numpy oracles for the tetraj tests.

Nothing here calls the code under test to produce an expected value: the modified D-H product,
the link Jacobians, the mass matrix, the potential energy, the rounded-polygon path and the
profile of eq. (6)-(7) are written from the paper and from textbook formulas. The module also builds
the paper's robot and problem (Section III, Tables I-II) directly from ``tetraj._core`` objects.

The import of ``tetraj._core`` is unconditional on purpose: a missing extension fails every test.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.special import fresnel
from tetraj import _core  # noqa: F401  (a missing extension must fail, never skip)

core = _core

# ----------------------------------------------------------------------------------------------
# Rotations and homogeneous transforms
# ----------------------------------------------------------------------------------------------


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def homogeneous(R=None, p=None):
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def hrot_x(a):
    return homogeneous(R=rot_x(a))


def hrot_z(a):
    return homogeneous(R=rot_z(a))


def htrans(x=0.0, y=0.0, z=0.0):
    return homogeneous(p=[x, y, z])


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def unskew(S):
    """Vector of the skew-symmetric part of S."""
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


def rotation_angle(R_a, R_b):
    """Angle [rad] of R_a^T R_b, robust for small angles."""
    E = R_a.T @ R_b
    s = np.linalg.norm(unskew(E))
    c = 0.5 * (np.trace(E) - 1.0)
    return math.atan2(s, c)


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def random_inertia(rng, scale=0.02):
    """Symmetric positive-definite inertia tensor whose principal moments satisfy the triangle
    inequality (built from positive second moments a, b, c of a mass distribution)."""
    a, b, c = rng.uniform(0.1, 1.0, size=3) * scale
    D = np.diag([b + c, a + c, a + b])
    Q = random_rotation(rng)
    return Q @ D @ Q.T


# ----------------------------------------------------------------------------------------------
# A plain-numpy robot description (the oracle side) and its conversion to _core objects
# ----------------------------------------------------------------------------------------------

PAPER_DH = [  # (alpha_{i-1}, a_{i-1}, d_i, theta_offset), Table I
    (0.0, 0.0, 0.0, 0.0),
    (-math.pi / 2, 0.051, 0.0, 0.0),
    (0.0, 0.295, 0.0, 0.0),
    (-math.pi / 2, 0.0973, 0.3435, 0.0),
    (math.pi / 2, 0.0, 0.0, 0.0),
    (-math.pi / 2, 0.0, 0.0, 0.0),
]
PAPER_MASSES = [1.5, 3.5, 1.5, 3.0, 2.5, 0.5]
PAPER_QD_MAX = [1.0] * 6
PAPER_QDD_MAX = [1.5] * 6
PAPER_TAU_MAX = [10.0, 65.0, 45.0, 25.0, 10.0, 5.0]
PAPER_VISCOUS = [10.0, 8.0, 6.0, 5.0, 2.0, 1.0]
GRAVITY = np.array([0.0, 0.0, -9.81])
PAPER_CORNERS = np.array([[0.2, -0.1, -0.05], [0.5, -0.1, -0.05], [0.5, 0.1, -0.05], [0.2, 0.1, -0.05]])
PAPER_RADIUS = 0.03
PAPER_TOOL_R = rot_x(math.pi)
PAPER_SEED = np.deg2rad([-23.5, -75.0, 70.6, 0.0, 4.4, -23.5])
PAPER_X = (10.498, 8.394, 0.568)


class RobotData:
    """Oracle-side robot: D-H rows, masses, com (frame i), inertia about com (frame i), tool."""

    def __init__(self, dh, masses, coms=None, inertias=None, tool_R=None, tool_p=None, gravity=GRAVITY):
        self.dh = [tuple(float(v) for v in row) for row in dh]
        self.n = len(self.dh)
        self.masses = np.array(masses, dtype=float)
        self.coms = np.zeros((self.n, 3)) if coms is None else np.array(coms, dtype=float)
        self.inertias = np.zeros((self.n, 3, 3)) if inertias is None else np.array(inertias, dtype=float)
        self.tool_R = np.eye(3) if tool_R is None else np.array(tool_R, dtype=float)
        self.tool_p = np.zeros(3) if tool_p is None else np.array(tool_p, dtype=float)
        self.gravity = np.array(gravity, dtype=float)
        self.qd_max = np.array(PAPER_QD_MAX)
        self.qdd_max = np.array(PAPER_QDD_MAX)
        self.tau_max = np.array(PAPER_TAU_MAX)
        self.viscous = np.array(PAPER_VISCOUS)

    # -- _core construction -------------------------------------------------------------------
    def spec(self, name="oracle-robot"):
        dh = [core.DhRow(alpha=r[0], a=r[1], d=r[2], theta_offset=r[3]) for r in self.dh]
        links = [
            core.LinkInertia(
                mass=float(self.masses[i]), com=self.coms[i].copy(), inertia=self.inertias[i].copy()
            )
            for i in range(self.n)
        ]
        joints = [
            core.JointLimits(
                qd_max=float(self.qd_max[i]),
                qdd_max=float(self.qdd_max[i]),
                tau_max=float(self.tau_max[i]),
                viscous=float(self.viscous[i]),
            )
            for i in range(self.n)
        ]
        return core.RobotSpec(
            name=name,
            dh=dh,
            links=links,
            joints=joints,
            gravity=self.gravity.copy(),
            tool=core.Pose(R=self.tool_R.copy(), p=self.tool_p.copy()),
        )

    def model(self):
        return core.RobotModel(self.spec())

    def solver(self):
        return core.RobotSolver(self.model())


def paper_robot_data(tool_R=None, tool_p=None):
    return RobotData(PAPER_DH, PAPER_MASSES, tool_R=tool_R, tool_p=tool_p)


def random_rigid_robot_data(seed=7, tool=True):
    """Paper kinematics with non-zero com offsets and full random inertia tensors."""
    rng = np.random.default_rng(seed)
    coms = rng.uniform(-0.06, 0.06, size=(6, 3))
    inertias = np.array([random_inertia(rng, scale=0.02 * m) for m in PAPER_MASSES])
    tool_R = rpy(0.3, -0.2, 0.5) if tool else None
    tool_p = np.array([0.01, -0.02, 0.08]) if tool else None
    return RobotData(PAPER_DH, PAPER_MASSES, coms=coms, inertias=inertias, tool_R=tool_R, tool_p=tool_p)


# ----------------------------------------------------------------------------------------------
# Kinematics oracle: T = prod RotX(alpha) TransX(a) RotZ(q + offset) TransZ(d), times the tool
# ----------------------------------------------------------------------------------------------


def dh_frames(robot: RobotData, q):
    """4x4 transforms of frames 0..n in the base frame (frame 0 = identity)."""
    T = np.eye(4)
    out = [T.copy()]
    for (alpha, a, d, off), qi in zip(robot.dh, q):
        T = T @ hrot_x(alpha) @ htrans(x=a) @ hrot_z(qi + off) @ htrans(z=d)
        out.append(T.copy())
    return out


def dh_fk(robot: RobotData, q):
    """4x4 tool transform."""
    return dh_frames(robot, q)[-1] @ homogeneous(R=robot.tool_R, p=robot.tool_p)


def com_positions(robot: RobotData, q, frames=None):
    frames = dh_frames(robot, q) if frames is None else frames
    return np.array([frames[i + 1][:3, :3] @ robot.coms[i] + frames[i + 1][:3, 3] for i in range(robot.n)])


def geometric_jacobian(robot: RobotData, q):
    """Analytic [v; w] Jacobian of the tool point (joint i turns about z_i through o_i)."""
    frames = dh_frames(robot, q)
    p = dh_fk(robot, q)[:3, 3]
    J = np.zeros((6, robot.n))
    for j in range(robot.n):
        z = frames[j + 1][:3, 2]
        o = frames[j + 1][:3, 3]
        J[:3, j] = np.cross(z, p - o)
        J[3:, j] = z
    return J


def link_jacobians(robot: RobotData, q):
    """For every link i: (Jv of its centre of mass, Jw, R_i), analytic."""
    frames = dh_frames(robot, q)
    coms = com_positions(robot, q, frames)
    out = []
    for i in range(robot.n):
        Jv = np.zeros((3, robot.n))
        Jw = np.zeros((3, robot.n))
        for j in range(i + 1):
            z = frames[j + 1][:3, 2]
            o = frames[j + 1][:3, 3]
            Jv[:, j] = np.cross(z, coms[i] - o)
            Jw[:, j] = z
        out.append((Jv, Jw, frames[i + 1][:3, :3]))
    return out


def mass_matrix(robot: RobotData, q):
    """M(q) = sum_i m_i Jv_i^T Jv_i + Jw_i^T R_i I_i R_i^T Jw_i."""
    M = np.zeros((robot.n, robot.n))
    for i, (Jv, Jw, R) in enumerate(link_jacobians(robot, q)):
        M += robot.masses[i] * Jv.T @ Jv + Jw.T @ (R @ robot.inertias[i] @ R.T) @ Jw
    return M


def potential_energy(robot: RobotData, q):
    """V = -sum_i m_i g . c_i(q)."""
    return -float(np.sum(robot.masses * (com_positions(robot, q) @ robot.gravity)))


def gravity_torque_fd(robot: RobotData, q, h=1e-6):
    """dV/dq by central differences of the potential energy."""
    q = np.asarray(q, dtype=float)
    g = np.zeros(robot.n)
    for j in range(robot.n):
        e = np.zeros(robot.n)
        e[j] = h
        g[j] = (potential_energy(robot, q + e) - potential_energy(robot, q - e)) / (2 * h)
    return g


def kinetic_energy_fd(robot: RobotData, q, qd, h=1e-6):
    """T = sum_i 1/2 m_i |v_i|^2 + 1/2 w_i^T (R_i I_i R_i^T) w_i with v_i and w_i from central
    differences of the numpy FK along qd (q(t) = q + t qd)."""
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    fp, fm, f0 = dh_frames(robot, q + h * qd), dh_frames(robot, q - h * qd), dh_frames(robot, q)
    cp, cm = com_positions(robot, q + h * qd, fp), com_positions(robot, q - h * qd, fm)
    T = 0.0
    for i in range(robot.n):
        v = (cp[i] - cm[i]) / (2 * h)
        R0 = f0[i + 1][:3, :3]
        Rd = (fp[i + 1][:3, :3] - fm[i + 1][:3, :3]) / (2 * h)
        w = unskew(Rd @ R0.T)
        T += 0.5 * robot.masses[i] * v @ v + 0.5 * w @ (R0 @ robot.inertias[i] @ R0.T) @ w
    return T


def lagrange_torque(robot: RobotData, q, qd, qdd, h=1e-6):
    """Rigid-body torque from the Lagrangian: M qdd + Mdot qd - 1/2 d/dq (qd^T M qd) + G, with M from
    the analytic link Jacobians and the q-derivatives of M by central differences."""
    q, qd, qdd = (np.asarray(v, dtype=float) for v in (q, qd, qdd))
    M = mass_matrix(robot, q)
    Mdot = (mass_matrix(robot, q + h * qd) - mass_matrix(robot, q - h * qd)) / (2 * h)
    dT = np.zeros(robot.n)
    for k in range(robot.n):
        e = np.zeros(robot.n)
        e[k] = h
        dT[k] = 0.5 * qd @ ((mass_matrix(robot, q + e) - mass_matrix(robot, q - e)) / (2 * h)) @ qd
    G = np.zeros(robot.n)
    for i, (Jv, _, _) in enumerate(link_jacobians(robot, q)):
        G -= robot.masses[i] * Jv.T @ robot.gravity
    return M @ qdd + Mdot @ qd - dT + G


# ----------------------------------------------------------------------------------------------
# Finite differences
# ----------------------------------------------------------------------------------------------


def fd_weights(offsets, order):
    """Weights w with sum_j w_j f(x + o_j h) = h^order f^(order)(x) + O(h^len(offsets)-order)."""
    o = np.asarray(offsets, dtype=float)
    m = len(o)
    A = np.array([o**k / math.factorial(k) for k in range(m)])
    b = np.zeros(m)
    b[order] = 1.0
    return np.linalg.solve(A, b)


def fd_derivative(f, x, h, order=1, offsets=(-2, -1, 0, 1, 2)):
    """Finite-difference derivative of a (vector-valued) function of a scalar."""
    w = fd_weights(offsets, order)
    vals = [np.asarray(f(x + o * h), dtype=float) for o in offsets]
    return sum(wi * vi for wi, vi in zip(w, vals)) / h**order


def trapezoid(y, t):
    y = np.asarray(y, dtype=float)
    t = np.asarray(t, dtype=float)
    dt = np.diff(t)
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * dt.reshape((-1,) + (1,) * (y.ndim - 1))))


def simpson(f, a, b, n=2000):
    """Composite Simpson rule with n (even) intervals; f is called on one float at a time."""
    if b <= a:
        return 0.0
    n += n % 2
    x = np.linspace(a, b, n + 1)
    y = np.array([f(v) for v in x], dtype=float)
    w = np.ones(n + 1)
    w[1:-1:2] = 4.0
    w[2:-1:2] = 2.0
    return float((b - a) / (3 * n) * np.dot(w, y))


# ----------------------------------------------------------------------------------------------
# Rounded polygon path (Fig. 3, eq. 13-14), written from geometry
# ----------------------------------------------------------------------------------------------


def line_on(seg, u):
    """Point and unit tangent at local arc length u of a ("line", A, B) segment."""
    d = (seg[2] - seg[1]) / np.linalg.norm(seg[2] - seg[1])
    return seg[1] + u * d, d


def lay_out(path, lengths):
    """Set a path oracle's segment lengths, boundaries (cumulative, from 0) and total length."""
    path.lengths = [float(v) for v in lengths]
    path.boundaries = np.concatenate([[0.0], np.cumsum(path.lengths)])
    path.length = float(path.boundaries[-1])


class RoundedPolygon:
    """Closed polygon whose corners are rounded by tangent arcs of radius r. Starts at the tangent
    point after corners[0] on the edge corners[0] -> corners[1] and goes around. Segments: line,
    arc, line, arc, ..., the last arc being the one at corners[0]."""

    def __init__(self, corners, r):
        c = np.asarray(corners, dtype=float)
        k = len(c)
        self.r = float(r)
        before, after, centres, normals, angles = [], [], [], [], []
        for i in range(k):
            d_in = c[i] - c[i - 1]
            d_in /= np.linalg.norm(d_in)
            d_out = c[(i + 1) % k] - c[i]
            d_out /= np.linalg.norm(d_out)
            theta = math.acos(np.clip(d_in @ d_out, -1.0, 1.0))  # turning angle
            L = r * math.tan(theta / 2)
            w = np.cross(d_in, d_out)
            w /= np.linalg.norm(w)
            A = c[i] - L * d_in
            before.append(A)
            after.append(c[i] + L * d_out)
            centres.append(A + r * np.cross(w, d_in))
            normals.append(w)
            angles.append(theta)
        self.segments = []
        for i in range(k):
            j = (i + 1) % k
            self.segments.append(("line", after[i], before[j]))
            self.segments.append(("arc", centres[j], before[j], normals[j], angles[j]))
        lay_out(
            self, [np.linalg.norm(g[2] - g[1]) if g[0] == "line" else self.r * g[4] for g in self.segments]
        )
        self.tangent_points = [after[0]]
        for i in range(k):
            j = (i + 1) % k
            self.tangent_points += [before[j], after[j]]

    def segment_index(self, s):
        k = int(np.searchsorted(self.boundaries, s, side="right") - 1)
        return min(max(k, 0), len(self.segments) - 1)

    def eval_on(self, k, s):
        """P, P', P'' at global s, with the formulas of segment k."""
        seg = self.segments[k]
        u = s - self.boundaries[k]
        if seg[0] == "line":
            return (*line_on(seg, u), np.zeros(3))
        C, A, w = seg[1], seg[2], seg[3]
        r = self.r
        U = (A - C) / r
        V = np.cross(w, U)
        ca, sa = math.cos(u / r), math.sin(u / r)
        p = C + r * (ca * U + sa * V)
        dp = -sa * U + ca * V
        ddp = -(ca * U + sa * V) / r
        return p, dp, ddp

    def eval(self, s):
        return self.eval_on(self.segment_index(s), s)


class BlendedPolyline:
    """Polyline through ``points`` whose corners are rounded by tangent arcs, one radius per corner
    (inner points of an open polyline, every point of a closed one); a corner whose edges are
    collinear keeps no arc. Segments as tuples ("line", A, B) / ("arc", C, A, w, theta, r)."""

    def __init__(self, points, radii, closed):
        c = np.asarray(points, dtype=float)
        k = len(c)
        corners = range(k) if closed else range(1, k - 1)
        radius = dict(zip(corners, radii))
        start = {i: c[i] for i in range(k)}  # where the path leaves point i (after its arc)
        end = {i: c[i] for i in range(k)}  # where the path reaches point i (before its arc)
        arcs = {}
        self.turn = {}
        for i in corners:
            d_in = c[i] - c[i - 1]
            d_in = d_in / np.linalg.norm(d_in)
            d_out = c[(i + 1) % k] - c[i]
            d_out = d_out / np.linalg.norm(d_out)
            theta = math.acos(np.clip(d_in @ d_out, -1.0, 1.0))
            self.turn[i] = theta
            if theta < 1e-9:
                continue
            r = radius[i]
            L = r * math.tan(theta / 2)
            w = np.cross(d_in, d_out)
            w /= np.linalg.norm(w)
            end[i] = c[i] - L * d_in
            start[i] = c[i] + L * d_out
            arcs[i] = ("arc", end[i] + r * np.cross(w, d_in), end[i], w, theta, r)
        self.segments = []
        self.waypoint_s = [0.0] * k
        s = 0.0
        for e in range(k if closed else k - 1):
            j = (e + 1) % k
            self.segments.append(("line", start[e], end[j]))
            s += float(np.linalg.norm(end[j] - start[e]))
            if j in arcs:
                self.segments.append(arcs[j])
                self.waypoint_s[j] = s + 0.5 * arcs[j][5] * arcs[j][4]
                s += arcs[j][5] * arcs[j][4]
            elif j != 0:
                self.waypoint_s[j] = s
        lay_out(self, [np.linalg.norm(g[2] - g[1]) if g[0] == "line" else g[5] * g[4] for g in self.segments])

    def eval_on(self, k, s):
        """P, P', P'' at global s, with the formulas of segment k."""
        seg = self.segments[k]
        u = s - self.boundaries[k]
        if seg[0] == "line":
            return (*line_on(seg, u), np.zeros(3))
        _, C, A, w, _, r = seg
        U = (A - C) / r
        V = np.cross(w, U)
        ca, sa = math.cos(u / r), math.sin(u / r)
        return C + r * (ca * U + sa * V), -sa * U + ca * V, -(ca * U + sa * V) / r


# ----------------------------------------------------------------------------------------------
# Clothoid (G2) corner blends, from scipy's Fresnel integrals (independent of the core's quadrature)
# ----------------------------------------------------------------------------------------------


def unit_clothoid_end(theta: float) -> tuple[float, float]:
    """int_0^1 (cos, sin)(theta x^2 / 2) dx by scipy's Fresnel integrals (phi = pi t^2 / 2)."""
    z = np.sqrt(theta / np.pi)
    S, C = fresnel(z)
    return float(C / z), float(S / z)


def clothoid_point(start, t, n, rate, u):
    """Oracle point and curvature vector of a clothoid starting straight: phi = rate u^2 / 2."""
    a = np.sqrt(np.pi / rate)
    S, C = fresnel(np.asarray(u) / a)
    phi = 0.5 * rate * np.asarray(u) ** 2
    p = start[None, :] + a * (C[:, None] * t[None, :] + S[:, None] * n[None, :])
    N = -np.sin(phi)[:, None] * t[None, :] + np.cos(phi)[:, None] * n[None, :]
    return p, (rate * np.asarray(u))[:, None] * N


def clothoid_corner(V, din, dout, tangent=None, deviation=None):
    """The symmetric clothoid pair at corner V: (A, B, L, theta, first(u), second(u)) with first/second
    giving oracle (p, P'') at local arc length u of the core's two segments."""
    theta = float(np.arctan2(np.linalg.norm(np.cross(din, dout)), din @ dout))
    fc, fs = unit_clothoid_end(theta)
    h = 0.5 * theta
    L = tangent / (fc + fs * np.tan(h)) if tangent is not None else deviation * np.cos(h) / fs
    T = L * (fc + fs * np.tan(h))
    A, B = V - T * din, V + T * dout
    n_a = dout - (dout @ din) * din
    n_a /= np.linalg.norm(n_a)
    n_b = -din + (din @ dout) * dout
    n_b /= np.linalg.norm(n_b)
    rate = theta / L**2

    def first(u):
        return clothoid_point(A, din, n_a, rate, u)

    def second(u):  # traversed from B backwards: local u of the core = L - u'
        p, k = clothoid_point(B, -dout, n_b, rate, L - np.asarray(u))
        return p, k

    return A, B, L, theta, first, second


class ClothoidPolyline:
    """Open polyline through ``points`` with every corner blended by the symmetric clothoid pair of
    :func:`clothoid_corner`, sized by the radius r (tangent length r tan(theta/2), as the arc of radius r)
    or by the deviation ``tolerance``; a corner whose edges are collinear keeps no blend. Segments as
    ("line", A, B) / ("clothoid", fn, L), fn(u) -> (p, P'') at local arc length u."""

    def __init__(self, points, radius=None, tolerance=None):
        c = np.asarray(points, dtype=float)
        k = len(c)
        start = {i: c[i] for i in range(k)}
        end = {i: c[i] for i in range(k)}
        pairs = {}
        self.turn, self.corner, self.deviation = {}, {}, {}
        for i in range(1, k - 1):
            d_in = (c[i] - c[i - 1]) / np.linalg.norm(c[i] - c[i - 1])
            d_out = (c[i + 1] - c[i]) / np.linalg.norm(c[i + 1] - c[i])
            theta = math.atan2(np.linalg.norm(np.cross(d_in, d_out)), d_in @ d_out)
            self.turn[i] = theta
            if theta < 1e-9:
                continue
            if tolerance is not None:
                A, B, L, _, first, second = clothoid_corner(c[i], d_in, d_out, deviation=tolerance)
            else:
                tangent = radius * math.tan(theta / 2)
                A, B, L, _, first, second = clothoid_corner(c[i], d_in, d_out, tangent=tangent)
            end[i], start[i] = A, B
            pairs[i] = (("clothoid", first, L), ("clothoid", second, L))
            self.corner[i] = (first, second, L)
        self.segments, self.waypoint_s, s = [], [0.0] * k, 0.0
        for e in range(k - 1):
            j = e + 1
            if np.linalg.norm(end[j] - start[e]) > 1e-12:
                self.segments.append(("line", start[e], end[j]))
                s += float(np.linalg.norm(end[j] - start[e]))
            if j in pairs:
                self.segments.extend(pairs[j])
                self.waypoint_s[j] = s + pairs[j][0][2]
                s += 2 * pairs[j][0][2]
            else:
                self.waypoint_s[j] = s
        lay_out(self, [np.linalg.norm(g[2] - g[1]) if g[0] == "line" else g[2] for g in self.segments])

    def eval_on(self, k, s):
        """P and P'' at global s, with the formulas of segment k."""
        seg = self.segments[k]
        u = s - self.boundaries[k]
        if seg[0] == "line":
            return line_on(seg, u)[0], np.zeros(3)
        p, ddp = seg[1](np.array([u]))
        return p[0], ddp[0]


def rodrigues(v):
    """exp([v]x): the rotation by |v| about v/|v|."""
    a = float(np.linalg.norm(v))
    if a == 0.0:
        return np.eye(3)
    K = skew(np.asarray(v, dtype=float) / a)
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def rotation_log(R):
    """The rotation vector phi with exp([phi]x) = R (angle < pi)."""
    angle = math.acos(np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0))
    if angle < 1e-12:
        return unskew(R)
    return angle / math.sin(angle) * unskew(R)


def slerp_smoothstep(key_s, key_R, s):
    """The documented interpolation law: R_i exp(lambda(sigma) Log(R_i^T R_i+1)), lambda the quintic
    smoothstep; constant outside the keys."""
    if s <= key_s[0]:
        return np.asarray(key_R[0])
    if s >= key_s[-1]:
        return np.asarray(key_R[-1])
    i = int(np.searchsorted(key_s, s, side="right") - 1)
    x = (s - key_s[i]) / (key_s[i + 1] - key_s[i])
    lam = 10 * x**3 - 15 * x**4 + 6 * x**5
    return key_R[i] @ rodrigues(lam * rotation_log(key_R[i].T @ key_R[i + 1]))


def paper_path_oracle():
    return RoundedPolygon(PAPER_CORNERS, PAPER_RADIUS)


def paper_path():
    return core.Path.rounded_polygon(
        PAPER_CORNERS.copy(), PAPER_RADIUS, True, core.ConstantOrientation(PAPER_TOOL_R)
    )


# ----------------------------------------------------------------------------------------------
# Profile of eq. (6)-(7) and s_e, from the paper's formulas
# ----------------------------------------------------------------------------------------------


def t_b_eq7(t_f, t_u, t_a):
    return (t_f - t_u - 2.0 * t_a) / 4.0


def sdd_max_eq8(t_f, t_u, t_a, s_e):
    t_b = t_b_eq7(t_f, t_u, t_a)
    return s_e / ((t_a + t_b) * (t_a + 2.0 * t_b + t_u))


class ProfileOracle:
    """sdd(t) written exactly as eq. (6) (with its own arguments), sddd its derivative, and sd, s
    obtained by integrating eq. (6) by hand, phase by phase."""

    def __init__(self, t_f, t_u, t_a, s_e):
        self.t_f, self.t_u, self.t_a, self.s_e = t_f, t_u, t_a, s_e
        self.t_b = t_b = t_b_eq7(t_f, t_u, t_a)
        self.A = sdd_max_eq8(t_f, t_u, t_a, s_e)
        self.T = np.cumsum([0.0, t_b, t_a, t_b, t_u, t_b, t_a, t_b])
        self.v_cruise = self.A * (t_a + t_b)
        # sd and s at the start of each phase, from the per-phase integrals below.
        self.v0 = [0.0]
        self.s0 = [0.0]
        for k in range(7):
            dur = self.T[k + 1] - self.T[k]
            dv, ds = self._phase_increment(k, dur)
            self.s0.append(self.s0[-1] + self.v0[-1] * dur + ds)
            self.v0.append(self.v0[-1] + dv)

    def phase(self, t):
        k = int(np.searchsorted(self.T, t, side="right") - 1)
        return min(max(k, 0), 6)

    def sdd_eq6(self, t, k=None):
        """Eq. (6), literally."""
        A, tb, ta, tu = self.A, self.t_b, self.t_a, self.t_u
        k = self.phase(t) if k is None else k
        pi = math.pi
        if k == 0:
            return A / 2 * (1 - math.cos(t / tb * pi))
        if k == 1:
            return A
        if k == 2:
            return A / 2 * (1 - math.cos((t - ta) / tb * pi))
        if k == 3:
            return 0.0
        if k == 4:
            return -A / 2 * (1 - math.cos((t - ta - tu) / tb * pi))
        if k == 5:
            return -A
        return -A / 2 * (1 - math.cos((t - 2 * ta - tu) / tb * pi))

    def sddd(self, t, k=None):
        """d/dt of eq. (6)."""
        A, tb, ta, tu = self.A, self.t_b, self.t_a, self.t_u
        k = self.phase(t) if k is None else k
        w = math.pi / tb
        if k == 0:
            return A / 2 * w * math.sin(t * w)
        if k == 2:
            return A / 2 * w * math.sin((t - ta) * w)
        if k == 4:
            return -A / 2 * w * math.sin((t - ta - tu) * w)
        if k == 6:
            return -A / 2 * w * math.sin((t - 2 * ta - tu) * w)
        return 0.0

    def _local(self, k, tau):
        """(delta sd, delta s - v0 tau) accumulated tau after the start of phase k. In local time the
        transitions of eq. (6) are A/2 (1 - cos(w tau)) [phases 0, 4 with sign] and
        A/2 (1 + cos(w tau)) [phases 2, 6 with sign], w = pi / t_b."""
        A, tb = self.A, self.t_b
        w = math.pi / tb
        if k in (1, 5):
            sign = 1.0 if k == 1 else -1.0
            return sign * A * tau, sign * A * tau**2 / 2
        if k == 3:
            return 0.0, 0.0
        sign = 1.0 if k in (0, 2) else -1.0
        cs = -1.0 if k in (0, 4) else 1.0  # sdd = sign A/2 (1 + cs cos(w tau))
        dv = sign * A / 2 * (tau + cs * math.sin(w * tau) / w)
        ds = sign * A / 2 * (tau**2 / 2 + cs * (1 - math.cos(w * tau)) / w**2)
        return dv, ds

    def _phase_increment(self, k, dur):
        return self._local(k, dur)

    def state(self, t, k=None):
        t = min(max(t, 0.0), self.t_f)
        k = self.phase(t) if k is None else k
        tau = t - self.T[k]
        dv, ds = self._local(k, tau)
        return self.s0[k] + self.v0[k] * tau + ds, self.v0[k] + dv, self.sdd_eq6(t, k), self.sddd(t, k)


# ----------------------------------------------------------------------------------------------
# The paper's problem, built once per test session
# ----------------------------------------------------------------------------------------------


@functools.cache
def paper_problem(samples=1000):
    model = paper_robot_data().model()
    return core.Problem(model, paper_path(), PAPER_SEED.copy(), core.ProblemOptions(samples=samples))


@functools.cache
def rigid_problem():
    """The paper path followed by the paper kinematics with random com and inertia (no tool offset,
    so the IK seed of the paper still applies)."""
    model = random_rigid_robot_data(tool=False).model()
    return core.Problem(model, paper_path(), PAPER_SEED.copy(), core.ProblemOptions(samples=1000))
