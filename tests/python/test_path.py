"""Path geometry (eq. 13-14, Fig. 3) against hand-computed points and the numpy rounded-polygon oracle."""

import math

import numpy as np
import oracles as O
import pytest
from oracles import core

R = O.PAPER_RADIUS
# Tangent points of the paper's rectangle, worked out by hand (corners +- r along the edges), in the
# order of travel P11 -> P21 -> P22 -> P31 -> P32 -> P41 -> P42 -> P12 -> P11.
TANGENT_POINTS = np.array(
    [
        [0.23, -0.10, -0.05],  # P11
        [0.47, -0.10, -0.05],  # P21
        [0.50, -0.07, -0.05],  # P22
        [0.50, 0.07, -0.05],  # P31
        [0.47, 0.10, -0.05],  # P32
        [0.23, 0.10, -0.05],  # P41
        [0.20, 0.07, -0.05],  # P42
        [0.20, -0.07, -0.05],  # P12
        [0.23, -0.10, -0.05],  # P11
    ]
)
ARC_CENTRES = {
    1: [0.47, -0.07, -0.05],
    3: [0.47, 0.07, -0.05],
    5: [0.23, 0.07, -0.05],
    7: [0.23, -0.07, -0.05],
}
SEG_LENGTHS = [0.24, math.pi * R / 2, 0.14, math.pi * R / 2, 0.24, math.pi * R / 2, 0.14, math.pi * R / 2]


@pytest.fixture(scope="module")
def path():
    return O.paper_path()


@pytest.fixture(scope="module")
def oracle():
    return O.paper_path_oracle()


def _interior_s(path, count_per_segment=25, margin=1e-4):
    b = np.asarray(path.boundaries)
    out = []
    for k in range(len(b) - 1):
        for s in np.linspace(b[k] + margin, b[k + 1] - margin, count_per_segment):
            out.append((k, float(s)))
    return out


def test_length_and_boundaries(path):
    expected_length = 2 * (0.3 + 0.2) - 8 * R + 2 * math.pi * R
    assert path.length == pytest.approx(expected_length, abs=1e-14)
    assert path.num_segments == 8
    np.testing.assert_allclose(path.boundaries, np.concatenate([[0.0], np.cumsum(SEG_LENGTHS)]), atol=1e-14)
    kinds = [path.segment(k).kind() for k in range(8)]
    assert kinds == ["line", "arc"] * 4
    for k in range(8):
        assert path.segment(k).length() == pytest.approx(SEG_LENGTHS[k], abs=1e-14)


def test_points_at_boundaries_are_the_tangent_points(path):
    b = path.boundaries
    for k in range(9):
        sample = path.eval(b[k])
        np.testing.assert_allclose(sample.p, TANGENT_POINTS[k], atol=1e-13, err_msg=f"boundary {k}")
        if 0 < k < 8:
            # one-sided: the end of segment k-1 and the start of segment k coincide
            np.testing.assert_allclose(path.eval_on(k - 1, b[k]).p, TANGENT_POINTS[k], atol=1e-13)
            np.testing.assert_allclose(path.eval_on(k, b[k]).p, TANGENT_POINTS[k], atol=1e-13)


def test_segment_index_convention(path):
    b = path.boundaries
    for k in range(8):
        assert path.segment_index(b[k]) == k
        assert path.segment_index(0.5 * (b[k] + b[k + 1])) == k
        assert path.eval(b[k]).segment == k
    assert path.segment_index(path.length) == 7
    assert path.eval(path.length).segment == 7


def test_eval_matches_oracle(path, oracle):
    for k, s in _interior_s(path):
        sample = path.eval(s)
        p, dp, ddp = oracle.eval_on(k, s)
        assert sample.segment == k
        assert sample.s == pytest.approx(s, abs=1e-15)
        np.testing.assert_allclose(sample.p, p, atol=1e-13)
        np.testing.assert_allclose(sample.dp, dp, atol=1e-12)
        np.testing.assert_allclose(sample.ddp, ddp, atol=1e-10)


def test_unit_tangent_and_curvature(path):
    for k, s in _interior_s(path):
        sample = path.eval(s)
        assert np.linalg.norm(sample.dp) == pytest.approx(1.0, abs=1e-12)
        if k % 2 == 0:
            np.testing.assert_allclose(sample.ddp, np.zeros(3), atol=1e-14)
            # the line's direction is the direction between its tangent points
            d = TANGENT_POINTS[k + 1] - TANGENT_POINTS[k]
            np.testing.assert_allclose(sample.dp, d / np.linalg.norm(d), atol=1e-12)
        else:
            to_centre = np.asarray(ARC_CENTRES[k]) - sample.p
            assert np.linalg.norm(to_centre) == pytest.approx(R, abs=1e-13)
            assert np.linalg.norm(sample.ddp) == pytest.approx(1.0 / R, rel=1e-12)
            np.testing.assert_allclose(sample.ddp, to_centre / R**2, atol=1e-10)
            assert abs(sample.dp @ sample.ddp) < 1e-10  # curvature normal to the tangent


def test_derivatives_match_finite_differences(path):
    h = 1e-4
    for k, s in _interior_s(path, count_per_segment=6, margin=5 * h):
        d1 = O.fd_derivative(lambda x, k=k: path.eval_on(k, x).p, s, h, order=1)
        d2 = O.fd_derivative(lambda x, k=k: path.eval_on(k, x).p, s, h, order=2)
        sample = path.eval_on(k, s)
        np.testing.assert_allclose(sample.dp, d1, atol=1e-9)
        np.testing.assert_allclose(sample.ddp, d2, atol=1e-5)


def test_continuity_at_boundaries(path):
    b = path.boundaries
    for k in range(1, 8):
        left, right = path.eval_on(k - 1, b[k]), path.eval_on(k, b[k])
        np.testing.assert_allclose(left.p, right.p, atol=1e-14)
        np.testing.assert_allclose(left.dp, right.dp, atol=1e-12)
        # P'' jumps between 0 and 1/r: the one-sided values are those of each segment
        line, arc = (left, right) if (k - 1) % 2 == 0 else (right, left)
        assert np.linalg.norm(line.ddp) < 1e-14
        assert np.linalg.norm(arc.ddp) == pytest.approx(1.0 / R, rel=1e-12)
    # closed path: the end meets the start, tangent-continuously
    np.testing.assert_allclose(path.eval(path.length).p, path.eval(0.0).p, atol=1e-14)
    np.testing.assert_allclose(path.eval(path.length).dp, path.eval(0.0).dp, atol=1e-12)


def test_constant_orientation(path):
    for _, s in _interior_s(path, count_per_segment=3):
        sample = path.eval(s)
        np.testing.assert_allclose(sample.R, O.PAPER_TOOL_R, atol=1e-15)
        np.testing.assert_array_equal(sample.w1, np.zeros(3))
        np.testing.assert_array_equal(sample.w2, np.zeros(3))


def test_general_rounded_polygon_matches_oracle():
    """A non-planar closed pentagon with unequal, non-right corners."""
    corners = np.array(
        [[0.2, -0.1, 0.0], [0.45, -0.12, 0.02], [0.5, 0.05, 0.05], [0.35, 0.18, 0.03], [0.15, 0.08, -0.02]]
    )
    r = 0.02
    path = core.Path.rounded_polygon(corners, r, True, core.ConstantOrientation(np.eye(3)))
    oracle = O.RoundedPolygon(corners, r)
    assert path.num_segments == 10
    assert path.length == pytest.approx(oracle.length, abs=1e-13)
    np.testing.assert_allclose(path.boundaries, oracle.boundaries, atol=1e-13)
    for k, s in _interior_s(path, count_per_segment=9):
        sample = path.eval(s)
        p, dp, ddp = oracle.eval_on(k, s)
        np.testing.assert_allclose(sample.p, p, atol=1e-13)
        np.testing.assert_allclose(sample.dp, dp, atol=1e-12)
        np.testing.assert_allclose(sample.ddp, ddp, atol=1e-10)


def test_open_rounded_polygon():
    corners = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.3, 0.2, 0.0]])
    r = 0.05
    path = core.Path.rounded_polygon(corners, r, False, core.ConstantOrientation(np.eye(3)))
    assert path.num_segments == 3
    assert [path.segment(k).kind() for k in range(3)] == ["line", "arc", "line"]
    assert path.length == pytest.approx(0.3 + 0.2 - 2 * r + math.pi / 2 * r, abs=1e-14)
    np.testing.assert_allclose(path.eval(0.0).p, corners[0], atol=1e-14)
    np.testing.assert_allclose(path.eval(path.length).p, corners[-1], atol=1e-14)
    np.testing.assert_allclose(path.eval(path.boundaries[1]).p, [0.25, 0.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(path.eval(path.boundaries[2]).p, [0.3, 0.05, 0.0], atol=1e-14)
    mid = path.eval(0.5 * (path.boundaries[1] + path.boundaries[2]))
    c = np.array([0.25, 0.05, 0.0])
    np.testing.assert_allclose(mid.p, c + r * np.array([math.sqrt(0.5), -math.sqrt(0.5), 0.0]), atol=1e-14)


def test_line_and_arc_segments():
    line = core.LineSegment(np.array([0.1, 0.2, 0.3]), np.array([0.4, -0.2, 0.3]))
    assert line.kind() == "line"
    assert line.length() == pytest.approx(0.5, abs=1e-15)
    pt = line.eval(0.2)
    np.testing.assert_allclose(pt.p, [0.1 + 0.2 * 0.6, 0.2 - 0.2 * 0.8, 0.3], atol=1e-15)
    np.testing.assert_allclose(pt.dp, [0.6, -0.8, 0.0], atol=1e-15)
    np.testing.assert_allclose(line.eval(2.0).p, [0.4, -0.2, 0.3], atol=1e-15)  # clamped

    centre = np.array([1.0, 2.0, 3.0])
    start = centre + np.array([0.0, 0.0, 0.2])  # U = +z
    normal = np.array([1.0, 0.0, 0.0])  # V = W x U = x cross z = -y
    arc = core.ArcSegment(centre, start, normal, math.pi / 3)
    assert arc.kind() == "arc"
    assert arc.length() == pytest.approx(0.2 * math.pi / 3, abs=1e-15)
    u = 0.1
    a = u / 0.2
    pt = arc.eval(u)
    np.testing.assert_allclose(
        pt.p,
        centre + 0.2 * (math.cos(a) * np.array([0, 0, 1]) + math.sin(a) * np.array([0, -1, 0])),
        atol=1e-15,
    )
    np.testing.assert_allclose(
        pt.dp, -math.sin(a) * np.array([0, 0, 1]) + math.cos(a) * np.array([0, -1, 0]), atol=1e-14
    )
    np.testing.assert_allclose(pt.ddp, (centre - pt.p) / 0.04, atol=1e-12)


def test_path_from_segments_equals_rounded_polygon(path):
    segs = []
    for k in range(8):
        if k % 2 == 0:
            segs.append(core.LineSegment(TANGENT_POINTS[k], TANGENT_POINTS[k + 1]))
        else:
            segs.append(
                core.ArcSegment(
                    np.array(ARC_CENTRES[k]), TANGENT_POINTS[k], np.array([0.0, 0.0, 1.0]), math.pi / 2
                )
            )
    built = core.Path(segs, core.ConstantOrientation(O.PAPER_TOOL_R))
    np.testing.assert_allclose(built.boundaries, path.boundaries, atol=1e-14)
    for _, s in _interior_s(path, count_per_segment=5):
        np.testing.assert_allclose(built.eval(s).p, path.eval(s).p, atol=1e-14)
        np.testing.assert_allclose(built.eval(s).ddp, path.eval(s).ddp, atol=1e-11)


# ---- bad inputs ------------------------------------------------------------------------------

ORIENT = core.ConstantOrientation(np.eye(3))


@pytest.mark.parametrize("radius", [0.0, -0.01, float("nan")])
def test_bad_radius_raises(radius):
    with pytest.raises(ValueError, match="(?i)radius"):
        core.Path.rounded_polygon(O.PAPER_CORNERS, radius, True, ORIENT)


def test_radius_too_large_for_an_edge_raises():
    # the 0.2 m edges need 2 r <= 0.2
    with pytest.raises(ValueError, match="(?i)radius|fit|edge"):
        core.Path.rounded_polygon(O.PAPER_CORNERS, 0.11, True, ORIENT)


def test_too_few_corners_raises():
    with pytest.raises(ValueError, match="(?i)corner"):
        core.Path.rounded_polygon(O.PAPER_CORNERS[:2], 0.01, True, ORIENT)
    with pytest.raises(ValueError, match="(?i)corner"):
        core.Path.rounded_polygon(O.PAPER_CORNERS[:1], 0.01, False, ORIENT)


def test_repeated_corner_raises():
    corners = np.array([O.PAPER_CORNERS[0], O.PAPER_CORNERS[1], O.PAPER_CORNERS[1], O.PAPER_CORNERS[2]])
    with pytest.raises(ValueError, match="(?i)corner|repeat|coincid|zero"):
        core.Path.rounded_polygon(corners, 0.01, True, ORIENT)


def test_gap_between_segments_raises():
    a, b = np.array([0.0, 0.0, 0.0]), np.array([0.1, 0.0, 0.0])
    c, d = np.array([0.1 + 1e-6, 0.0, 0.0]), np.array([0.2, 0.0, 0.0])
    with pytest.raises(ValueError, match="(?i)gap|meet|distan|apart|join|connect|continu"):
        core.Path([core.LineSegment(a, b), core.LineSegment(c, d)], ORIENT)


def test_corner_between_two_lines_raises():
    a, b, c = np.array([0.0, 0.0, 0.0]), np.array([0.1, 0.0, 0.0]), np.array([0.1, 0.1, 0.0])
    with pytest.raises(ValueError, match="(?i)tangent|angle|corner|turn"):
        core.Path([core.LineSegment(a, b), core.LineSegment(b, c)], ORIENT)


def test_collinear_lines_are_accepted():
    a, b, c = np.array([0.0, 0.0, 0.0]), np.array([0.1, 0.0, 0.0]), np.array([0.3, 0.0, 0.0])
    path = core.Path([core.LineSegment(a, b), core.LineSegment(b, c)], ORIENT)
    assert path.length == pytest.approx(0.3, abs=1e-15)


def test_empty_path_raises():
    with pytest.raises(ValueError):
        core.Path([], ORIENT)


def test_bad_segments_and_orientation_raise():
    with pytest.raises(ValueError):
        core.LineSegment(np.array([0.1, 0.2, 0.3]), np.array([0.1, 0.2, 0.3]))
    c, s0 = np.zeros(3), np.array([0.1, 0.0, 0.0])
    with pytest.raises(ValueError):
        core.ArcSegment(c, c, np.array([0.0, 0.0, 1.0]), 1.0)  # zero radius
    with pytest.raises(ValueError):
        core.ArcSegment(c, s0, np.array([1.0, 0.0, 0.0]), 1.0)  # normal along start - centre
    with pytest.raises(ValueError):
        core.ArcSegment(c, s0, np.array([0.0, 0.0, 1.0]), 0.0)
    with pytest.raises(ValueError):
        core.ArcSegment(c, s0, np.array([0.0, 0.0, 1.0]), 7.0)  # > 2 pi
    with pytest.raises(ValueError):
        core.ConstantOrientation(np.diag([1.0, 1.0, 1.1]))
    with pytest.raises(ValueError):
        core.ConstantOrientation(np.diag([1.0, 1.0, -1.0]))  # a reflection, det -1
