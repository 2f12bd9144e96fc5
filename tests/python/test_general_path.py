"""General paths: waypoint polylines with per-corner blend radii, arcs through three points and an
interpolated tool orientation, against closed forms, the numpy oracles and finite differences."""

import math
import re

import numpy as np
import oracles as O
import pytest
from oracles import core

EYE = core.ConstantOrientation(np.eye(3))

# A non-planar open polyline: over the top face of a box (z = 0), its edge and down its side (x = 0.46).
SEAM = np.array(
    [[0.30, -0.10, 0.00], [0.40, -0.10, 0.00], [0.46, -0.02, 0.00], [0.46, 0.06, -0.08], [0.46, 0.10, -0.08]]
)
SEAM_RADII = [0.03, 0.02, 0.02]

# A non-planar closed pentagon with unequal corners.
PENTAGON = np.array(
    [[0.2, -0.1, 0.0], [0.45, -0.12, 0.02], [0.5, 0.05, 0.05], [0.35, 0.18, 0.03], [0.15, 0.08, -0.02]]
)
PENTAGON_RADII = [0.01, 0.02, 0.03, 0.015, 0.025]


def _turn(a, b, c):
    d_in, d_out = (b - a) / np.linalg.norm(b - a), (c - b) / np.linalg.norm(c - b)
    return math.acos(np.clip(d_in @ d_out, -1.0, 1.0))


def _closed_form_length(points, radii, closed):
    """Sum of the edges, minus 2 r tan(theta/2) per corner, plus the arcs r theta."""
    k = len(points)
    edges = range(k) if closed else range(k - 1)
    total = sum(np.linalg.norm(points[(e + 1) % k] - points[e]) for e in edges)
    corners = range(k) if closed else range(1, k - 1)
    for r, i in zip(radii, corners):
        th = _turn(points[i - 1], points[i], points[(i + 1) % k])
        total += -2 * r * math.tan(th / 2) + r * th
    return total


def _interior(path, per_segment=7, margin=1e-3):
    b = np.asarray(path.boundaries)
    for k in range(len(b) - 1):
        m = min(margin, 0.2 * (b[k + 1] - b[k]))
        for s in np.linspace(b[k] + m, b[k + 1] - m, per_segment):
            yield k, float(s)


def _assert_tangent_continuous(path):
    b = path.boundaries
    for k in range(1, path.num_segments):
        left, right = path.eval_on(k - 1, b[k]), path.eval_on(k, b[k])
        np.testing.assert_allclose(left.p, right.p, atol=1e-13, err_msg=f"joint {k}")
        np.testing.assert_allclose(left.dp, right.dp, atol=1e-12, err_msg=f"joint {k}")


@pytest.mark.parametrize(
    ("points", "radii", "closed", "nseg"),
    [(SEAM, SEAM_RADII, False, 7), (PENTAGON, PENTAGON_RADII, True, 10)],
    ids=["open-3d", "closed-3d"],
)
def test_waypoint_path_matches_closed_forms_and_oracle(points, radii, closed, nseg):
    path = core.Path.from_waypoints(points, radii, closed, EYE)
    oracle = O.BlendedPolyline(points, radii, closed)
    assert path.num_segments == nseg == len(oracle.segments)
    assert path.length == pytest.approx(_closed_form_length(points, radii, closed), abs=1e-13)
    np.testing.assert_allclose(path.boundaries, oracle.boundaries, atol=1e-13)
    np.testing.assert_allclose(path.waypoint_s, oracle.waypoint_s, atol=1e-13)
    assert [path.segment(k).kind() for k in range(nseg)] == [g[0] for g in oracle.segments]
    for k, s in _interior(path):
        sample = path.eval_on(k, s)
        p, dp, ddp = oracle.eval_on(k, s)
        np.testing.assert_allclose(sample.p, p, atol=1e-13)
        np.testing.assert_allclose(sample.dp, dp, atol=1e-12)
        np.testing.assert_allclose(sample.ddp, ddp, atol=1e-10)
    _assert_tangent_continuous(path)
    if closed:
        np.testing.assert_allclose(path.eval(path.length).p, path.eval(0.0).p, atol=1e-13)
        np.testing.assert_allclose(path.eval(path.length).dp, path.eval(0.0).dp, atol=1e-12)
    else:
        np.testing.assert_allclose(path.eval(0.0).p, points[0], atol=1e-15)
        np.testing.assert_allclose(path.eval(path.length).p, points[-1], atol=1e-14)


def test_corner_arcs_have_their_radius_and_lie_in_the_plane_of_their_edges():
    path = core.Path.from_waypoints(SEAM, SEAM_RADII, False, EYE)
    for i in (1, 2, 3):
        arc = path.segment(2 * i - 1)
        r, th = SEAM_RADII[i - 1], _turn(SEAM[i - 1], SEAM[i], SEAM[i + 1])
        assert arc.radius == pytest.approx(r, abs=1e-15)
        assert arc.angle == pytest.approx(th, abs=1e-13)
        # the centre is r / cos(theta/2) from the corner, on the bisector, in the plane of the two edges
        assert np.linalg.norm(arc.centre - SEAM[i]) == pytest.approx(r / math.cos(th / 2), abs=1e-13)
        n = np.cross(SEAM[i] - SEAM[i - 1], SEAM[i + 1] - SEAM[i])
        n /= np.linalg.norm(n)
        assert abs((arc.centre - SEAM[i]) @ n) < 1e-14
        # tangent points r tan(theta/2) from the corner on both edges
        t = r * math.tan(th / 2)
        a, b = path.boundaries[2 * i - 1], path.boundaries[2 * i]
        d_in = (SEAM[i] - SEAM[i - 1]) / np.linalg.norm(SEAM[i] - SEAM[i - 1])
        d_out = (SEAM[i + 1] - SEAM[i]) / np.linalg.norm(SEAM[i + 1] - SEAM[i])
        np.testing.assert_allclose(path.eval(a).p, SEAM[i] - t * d_in, atol=1e-13)
        np.testing.assert_allclose(path.eval(b).p, SEAM[i] + t * d_out, atol=1e-13)
    # the corner at the box edge is not in a coordinate plane: the path is really 3-D
    n2 = path.segment(3).normal
    assert np.min(np.abs(n2)) > 0.1


def test_second_derivative_matches_finite_differences():
    path = core.Path.from_waypoints(SEAM, SEAM_RADII, False, EYE)
    h = 1e-4
    for k, s in _interior(path, per_segment=4, margin=5 * h):
        d1 = O.fd_derivative(lambda x, k=k: path.eval_on(k, x).p, s, h, order=1)
        d2 = O.fd_derivative(lambda x, k=k: path.eval_on(k, x).p, s, h, order=2)
        sample = path.eval_on(k, s)
        np.testing.assert_allclose(sample.dp, d1, atol=1e-9)
        np.testing.assert_allclose(sample.ddp, d2, atol=1e-5)


def test_equal_radii_reproduce_rounded_polygon():
    a = O.paper_path()
    b = core.Path.from_waypoints(O.PAPER_CORNERS, [O.PAPER_RADIUS] * 4, True, EYE)
    np.testing.assert_array_equal(a.boundaries, b.boundaries)
    for s in np.linspace(0, a.length, 37):
        np.testing.assert_array_equal(a.eval(s).p, b.eval(s).p)
    np.testing.assert_array_equal(a.waypoint_s, b.waypoint_s)


def test_straight_corner_takes_radius_zero_and_no_arc():
    pts = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.25, 0, 0], [0.25, 0.2, 0]])
    path = core.Path.from_waypoints(pts, [0.0, 0.05], False, EYE)
    assert [path.segment(k).kind() for k in range(path.num_segments)] == ["line", "line", "arc", "line"]
    assert path.length == pytest.approx(0.25 + 0.2 - 0.1 + math.pi / 2 * 0.05, abs=1e-14)
    assert path.waypoint_s[1] == pytest.approx(0.1, abs=1e-15)


@pytest.mark.parametrize(
    ("points", "radii", "expected"),
    [
        (SEAM, [0.03, 0.0, 0.02], r"radii\[1\]: expected > 0 m at points\[2\].*turns by.*got 0$"),
        (SEAM, [0.03, 0.02], "one blend radius per corner, 3"),
        (
            SEAM,
            [0.03, -0.01, 0.02],
            r"radii\[1\]: expected a finite radius >= 0 m \(corner at points\[2\]\), got -0.01",
        ),
        (SEAM, [0.2, 0.1, 0.02], r"do not fit on the edge points\[1\] -> points\[2\] \(length 0.1"),
        (
            np.array([[0.0, 0, 0], [0.1, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]),
            [0.01, 0.01],
            r"points\[1\] and points\[2\] coincide",
        ),
        (np.array([[0.0, 0, 0], [0.1, 0, 0], [0.05, 0, 0]]), [0.01], r"reverses at points\[1\]"),
        (SEAM[:1], [], "at least 2"),
    ],
)
def test_waypoint_errors_name_the_point_and_the_numbers(points, radii, expected):
    with pytest.raises(ValueError, match=expected):
        core.Path.from_waypoints(points, radii, False, EYE)


def test_radius_too_large_reports_what_would_fit():
    with pytest.raises(ValueError) as info:
        core.Path.from_waypoints(SEAM, [0.2, 0.1, 0.02], False, EYE)
    msg = str(info.value)
    # the edge points[1] -> points[2] is 0.1 m long; the two tangent lengths and the scale that fits
    t1 = 0.2 * math.tan(_turn(SEAM[0], SEAM[1], SEAM[2]) / 2)
    t2 = 0.1 * math.tan(_turn(SEAM[1], SEAM[2], SEAM[3]) / 2)
    needs = [float(x) for x in re.findall(r"needs r tan\(theta/2\) = ([0-9.e+-]+) m", msg)]
    assert needs == pytest.approx([t1, t2], rel=1e-9), msg
    scale = float(msg.split("scaling these radii by ")[1].split(" ")[0])
    assert scale == pytest.approx(0.1 / (t1 + t2), rel=1e-8)


# ---- arcs through three points ---------------------------------------------------------------


@pytest.mark.parametrize("span", [0.4, 2.0, 4.5])
def test_arc_through_three_points_has_the_circle_centre_and_radius(span):
    C = np.array([0.3, -0.05, 0.1])
    e1 = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)
    e2 = np.array([-1.0, 1.0, 1.0]) / math.sqrt(3)
    rho = 0.07

    def on(a):
        return C + rho * (math.cos(a) * e1 + math.sin(a) * e2)

    arc = core.ArcSegment.through(on(0.0), on(0.3 * span), on(span))
    assert arc.kind() == "arc"
    np.testing.assert_allclose(arc.centre, C, atol=1e-13)
    assert arc.radius == pytest.approx(rho, abs=1e-14)
    assert arc.angle == pytest.approx(span, abs=1e-12)
    assert arc.length() == pytest.approx(rho * span, abs=1e-13)
    np.testing.assert_allclose(arc.normal, np.cross(e1, e2), atol=1e-13)
    np.testing.assert_allclose(arc.eval(0.0).p, on(0.0), atol=1e-14)
    np.testing.assert_allclose(arc.eval(0.3 * arc.length()).p, on(0.3 * span), atol=1e-13)
    np.testing.assert_allclose(arc.eval(arc.length()).p, on(span), atol=1e-13)


@pytest.mark.parametrize(
    ("p0", "p1", "p2", "expected"),
    [
        ([0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], "collinear"),
        ([0, 0, 0], [0, 0, 0], [0.2, 0, 0], "3 distinct points"),
        ([0, 0, 0], [0.1, 0.1, 0], [0, 0, 0], r"\|end - start\| = 0 m"),
    ],
)
def test_arc_through_bad_points_raise(p0, p1, p2, expected):
    with pytest.raises(ValueError, match=expected):
        core.ArcSegment.through(np.array(p0, float), np.array(p1, float), np.array(p2, float))


# ---- orientation interpolation ---------------------------------------------------------------

KEY_S = [0.05, 0.2, 0.32, 0.6]
KEY_R = [O.rpy(math.pi, 0, 0), O.rpy(math.pi, 0.4, 0.1), O.rpy(2.8, 0.5, -0.6), O.rpy(math.pi, -0.2, 0.3)]


@pytest.fixture(scope="module")
def interpolated():
    return core.InterpolatedOrientation(KEY_S, KEY_R)


def test_interpolated_orientation_follows_the_documented_law(interpolated):
    assert interpolated.kind() == "interpolated"
    for s in np.linspace(0.0, 0.7, 71):
        np.testing.assert_allclose(interpolated.eval(s).R, O.slerp_smoothstep(KEY_S, KEY_R, s), atol=1e-14)
    for s, R in zip(KEY_S, KEY_R):
        np.testing.assert_allclose(interpolated.eval(s).R, R, atol=1e-14)
        assert np.linalg.norm(interpolated.eval(s).w1) < 1e-14
    np.testing.assert_allclose(
        interpolated.key_angles,
        [O.rotation_angle(KEY_R[i], KEY_R[i + 1]) for i in range(3)],
        atol=1e-12,
    )


def test_interpolated_orientation_derivatives_match_finite_differences(interpolated):
    """omega' = vee(dR/ds R^T) and omega'' = d omega'/ds, by 5-point differences of R(s)."""
    h = 1e-4
    checked = 0
    for s in np.linspace(0.051, 0.599, 41):
        if min(abs(s - k) for k in KEY_S) < 3 * h:
            continue
        checked += 1
        o = interpolated.eval(s)
        dR = O.fd_derivative(lambda x: interpolated.eval(x).R, s, h, order=1)
        w1 = O.unskew(dR @ np.asarray(o.R).T)
        np.testing.assert_allclose(o.w1, w1, atol=1e-8 * (1 + np.linalg.norm(w1)), err_msg=f"s={s}")
        w2 = O.fd_derivative(lambda x: interpolated.eval(x).w1, s, h, order=1)
        np.testing.assert_allclose(o.w2, w2, atol=1e-8 * (1 + np.linalg.norm(w2)), err_msg=f"s={s}")
    assert checked > 30


def test_interpolated_orientation_is_c2_at_the_keys_and_constant_outside(interpolated):
    for s in KEY_S[1:-1]:
        left, right = interpolated.eval(s - 1e-12), interpolated.eval(s + 1e-12)
        np.testing.assert_allclose(left.R, right.R, atol=1e-10)
        np.testing.assert_allclose(left.w1, right.w1, atol=1e-10)
        np.testing.assert_allclose(left.w2, right.w2, atol=1e-6)
    for s in (0.0, 0.04, 0.61, 1.0):
        o = interpolated.eval(s)
        np.testing.assert_allclose(o.R, KEY_R[0] if s < 0.05 else KEY_R[-1], atol=1e-15)
        assert np.linalg.norm(o.w1) == 0.0 and np.linalg.norm(o.w2) == 0.0


@pytest.mark.parametrize(
    ("s", "R", "expected"),
    [
        (
            [0.0, 0.1, 0.1],
            [np.eye(3)] * 3,
            r"^InterpolatedOrientation\.keys\[2\]: expected an arc length > s of key 1 = 0\.1 m \(key arc "
            r"lengths must increase\), got 0\.1 m$",
        ),
        ([0.0, 0.1], [np.eye(3)], "one rotation per key"),
        (
            [0.0, 0.1],
            [np.eye(3), O.rot_z(math.pi)],
            r"^InterpolatedOrientation\.keys\[1\]: expected keys 0 and 1 less than pi - 1e-6 rad apart "
            r".*, got 3\.141592654 rad$",
        ),
        (
            [0.0, 0.1],
            [np.eye(3), np.diag([1.0, 1.0, -1.0])],
            re.escape(
                "InterpolatedOrientation.keys[1].R: expected a rotation matrix (orthonormal to 1e-9, det "
                "+1), got "
                "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]"
            ),
        ),
        ([], [], "at least 1"),
    ],
)
def test_interpolated_orientation_bad_keys_raise(s, R, expected):
    with pytest.raises(ValueError, match=expected):
        core.InterpolatedOrientation(s, R)


def test_joint_derivatives_follow_the_interpolated_orientation():
    """g' and g'' of the IK along a path with a turning tool match differences of converged IK
    solutions for the oracle poses (P from the numpy polyline, R from the numpy slerp law)."""
    pts = np.array([[0.25, -0.1, -0.05], [0.45, -0.1, -0.05], [0.45, 0.1, -0.05]])
    oracle = O.BlendedPolyline(pts, [0.04], False)
    key_s = [0.0, 0.12, oracle.length]
    key_R = [O.PAPER_TOOL_R, O.rpy(math.pi, 0.35, 0.0), O.rpy(math.pi, 0.35, 0.5)]
    orientation = core.InterpolatedOrientation(key_s, key_R)
    path = core.Path.from_waypoints(pts, [0.04], False, orientation)
    robot = O.paper_robot_data().model()
    problem = core.Problem(robot, path, O.PAPER_SEED, core.ProblemOptions())
    jp = problem.joint_path
    solver = core.RobotSolver(robot)
    options = core.IkOptions(tolerance=1e-13, max_iterations=200)
    ss, seg = np.asarray(jp.s), np.asarray(jp.segment)

    def q_of(x, k, seed):
        target = core.Pose(R=O.slerp_smoothstep(key_s, key_R, x), p=oracle.eval_on(k, x)[0])
        res = core.solve_ik(solver, target, seed, options)
        assert res.residual <= 1e-12
        return np.asarray(res.q)

    h = 2e-3
    for target_s in (0.06, 0.1, 0.15, 0.25, 0.33):
        i = int(np.argmin(np.abs(ss - target_s)))
        k, s = int(seg[i]), float(ss[i])
        seed = np.asarray(jp.q[i])
        stencil = (-3, -2, -1, 0, 1, 2, 3)
        g1 = O.fd_derivative(lambda x, k=k, seed=seed: q_of(x, k, seed), s, h, order=1, offsets=stencil)
        g2 = O.fd_derivative(lambda x, k=k, seed=seed: q_of(x, k, seed), s, h, order=2, offsets=stencil)
        np.testing.assert_allclose(jp.dq[i], g1, atol=1e-6 * max(1.0, np.abs(g1).max()), err_msg=f"s={s}")
        np.testing.assert_allclose(jp.ddq[i], g2, atol=1e-4 * max(1.0, np.abs(g2).max()), err_msg=f"s={s}")
        # the tool really turns there
        assert np.linalg.norm(path.eval_on(k, s).w1) > 0.1


# ---- continuity reports and with_orientation -------------------------------------------------


def test_tangent_continuity_reports_angles_gaps_and_curvature_jumps():
    a, b, c = np.zeros(3), np.array([0.1, 0, 0]), np.array([0.1, 0.1, 0])
    d = np.array([0.1 + 3e-6, 0.2, 0])
    segs = [core.LineSegment(a, b), core.LineSegment(b, c), core.LineSegment(c, d)]
    joints = core.tangent_continuity(segs)
    assert [j.index for j in joints] == [0, 1]
    assert joints[0].s == pytest.approx(0.1, abs=1e-15)
    assert joints[0].angle == pytest.approx(math.pi / 2, abs=1e-14)
    assert joints[0].gap == 0.0
    assert joints[1].angle == pytest.approx(math.atan2(3e-6, 0.1), abs=1e-14)
    paper = O.paper_path()
    for j in core.tangent_continuity(paper.segments()):
        assert j.angle < 1e-12 and j.gap < 1e-15
        assert j.curvature_jump == pytest.approx(1 / O.PAPER_RADIUS, rel=1e-9)
    with pytest.raises(
        ValueError,
        match=r"turns by 1.57079\d* rad \(90 deg\) between segment 1 \(line\) and "
        r"segment 2 \(line\) at s = 0.1 m \(gap 0 m",
    ):
        core.Path(segs[:2], EYE)
    with pytest.raises(ValueError, match=r"gap 0.0001 m"):
        core.Path([core.LineSegment(a, b), core.LineSegment(b + [1e-4, 0, 0], b + [0.2, 0, 0])], EYE)


def test_with_orientation_keeps_the_geometry():
    path = core.Path.from_waypoints(SEAM, SEAM_RADII, False, EYE)
    turned = path.with_orientation(
        core.InterpolatedOrientation([0.0, path.length], [np.eye(3), O.rot_y(0.4)])
    )
    assert path.orientation.kind() == "constant" and turned.orientation.kind() == "interpolated"
    np.testing.assert_array_equal(path.boundaries, turned.boundaries)
    np.testing.assert_array_equal(path.waypoint_s, turned.waypoint_s)
    assert np.linalg.norm(turned.eval(0.5 * path.length).w1) > 0
