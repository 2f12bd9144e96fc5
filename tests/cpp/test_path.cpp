// Rounded-polygon paths against hand-computed geometry: lengths, tangent points, unit tangents,
// curvature 1/r towards the centre, finite differences of P; bad inputs throw invalid_argument.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tetraj/path.hpp"
#include "tetraj/pose_path.hpp"

namespace {

using tetraj::ArcSegment;
using tetraj::ConstantOrientation;
using tetraj::InterpolatedOrientation;
using tetraj::LineSegment;
using tetraj::Matrix3;
using tetraj::Path;
using tetraj::Segment;
using tetraj::Vector3;

const double kPi = 3.14159265358979323846;
const double kR = 0.03;

std::shared_ptr<const ConstantOrientation> down() {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // rot_x(pi)
  return std::make_shared<ConstantOrientation>(R);
}

std::vector<Vector3> paper_corners() {
  return {Vector3(0.2, -0.1, -0.05), Vector3(0.5, -0.1, -0.05), Vector3(0.5, 0.1, -0.05),
          Vector3(0.2, 0.1, -0.05)};
}

Path paper_path() { return Path::rounded_polygon(paper_corners(), kR, true, down()); }

// field() of the InputError f throws ("no exception" / the other exception's message if it throws none).
template <class F>
std::string field_of(F&& f) {
  try {
    f();
  } catch (const tetraj::InputError& e) {
    return e.field();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "no exception";
}

// P11, P21, P22, P31, P32, P41, P42, P12, P11 (corners +- r along the edges).
const std::vector<Vector3> kTangent = {
    Vector3(0.23, -0.10, -0.05), Vector3(0.47, -0.10, -0.05), Vector3(0.50, -0.07, -0.05),
    Vector3(0.50, 0.07, -0.05),  Vector3(0.47, 0.10, -0.05),  Vector3(0.23, 0.10, -0.05),
    Vector3(0.20, 0.07, -0.05),  Vector3(0.20, -0.07, -0.05), Vector3(0.23, -0.10, -0.05)};
const std::vector<Vector3> kCentre = {Vector3(0.47, -0.07, -0.05), Vector3(0.47, 0.07, -0.05),
                                      Vector3(0.23, 0.07, -0.05), Vector3(0.23, -0.07, -0.05)};

TEST(RoundedPolygon, LengthsAndBoundaries) {
  const Path path = paper_path();
  EXPECT_NEAR(path.length(), 2 * (0.3 + 0.2) - 8 * kR + 2 * kPi * kR, 1e-14);
  ASSERT_EQ(path.num_segments(), 8);
  const double quarter = kPi * kR / 2;
  const double lengths[8] = {0.24, quarter, 0.14, quarter, 0.24, quarter, 0.14, quarter};
  double b = 0.0;
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(path.boundaries()[k], b, 1e-14) << k;
    EXPECT_NEAR(path.segment(k).length(), lengths[k], 1e-14) << k;
    EXPECT_EQ(path.segment(k).kind(), k % 2 == 0 ? "line" : "arc");
    b += lengths[k];
  }
  EXPECT_NEAR(path.boundaries()[8], b, 1e-14);
}

TEST(RoundedPolygon, TangentPointsAndContinuity) {
  const Path path = paper_path();
  for (int k = 0; k <= 8; ++k) {
    const double s = path.boundaries()[k];
    EXPECT_LT((path.eval(s).point.p - kTangent[k]).norm(), 1e-13) << k;
    if (k > 0 && k < 8) {
      const auto left = path.eval_on(k - 1, s), right = path.eval_on(k, s);
      EXPECT_LT((left.point.p - right.point.p).norm(), 1e-14);
      EXPECT_LT((left.point.dp - right.point.dp).norm(), 1e-12);
      EXPECT_EQ(path.segment_index(s), k);
    }
  }
  EXPECT_EQ(path.segment_index(path.length()), 7);
}

TEST(RoundedPolygon, TangentCurvatureAndFiniteDifferences) {
  const Path path = paper_path();
  const double h = 1e-4;
  for (int k = 0; k < 8; ++k) {
    const double a = path.boundaries()[k], b = path.boundaries()[k + 1];
    for (int j = 1; j < 10; ++j) {
      const double s = a + (b - a) * j / 10.0;
      const auto smp = path.eval(s);
      ASSERT_EQ(smp.segment, k);
      EXPECT_NEAR(smp.point.dp.norm(), 1.0, 1e-12);
      if (k % 2 == 0) {
        EXPECT_LT(smp.point.ddp.norm(), 1e-14);
        const Vector3 d = (kTangent[k + 1] - kTangent[k]).normalized();
        EXPECT_LT((smp.point.dp - d).norm(), 1e-12);
        EXPECT_LT((smp.point.p - (kTangent[k] + (s - a) * d)).norm(), 1e-13);
      } else {
        const Vector3 to_c = kCentre[k / 2] - smp.point.p;
        EXPECT_NEAR(to_c.norm(), kR, 1e-13);
        EXPECT_NEAR(smp.point.ddp.norm(), 1.0 / kR, 1e-10);
        EXPECT_LT((smp.point.ddp - to_c / (kR * kR)).norm(), 1e-9);
      }
      auto P = [&](double x) { return path.eval_on(k, x).point.p; };
      const Vector3 d1 = (-P(s + 2 * h) + 8 * P(s + h) - 8 * P(s - h) + P(s - 2 * h)) / (12 * h);
      const Vector3 d2 =
          (-P(s + 2 * h) + 16 * P(s + h) - 30 * P(s) + 16 * P(s - h) - P(s - 2 * h)) / (12 * h * h);
      EXPECT_LT((smp.point.dp - d1).norm(), 1e-9);
      EXPECT_LT((smp.point.ddp - d2).norm(), 1e-5);
      EXPECT_LT((smp.orientation.R - down()->rotation()).norm(), 1e-15);
      EXPECT_EQ(smp.orientation.w1.norm(), 0.0);
    }
  }
}

TEST(RoundedPolygon, OpenPolyline) {
  const std::vector<Vector3> c = {Vector3(0, 0, 0), Vector3(0.3, 0, 0), Vector3(0.3, 0.2, 0)};
  const Path path = Path::rounded_polygon(c, 0.05, false, down());
  ASSERT_EQ(path.num_segments(), 3);
  EXPECT_NEAR(path.length(), 0.5 - 0.1 + kPi / 2 * 0.05, 1e-14);
  EXPECT_LT((path.eval(0.0).point.p - c[0]).norm(), 1e-14);
  EXPECT_LT((path.eval(path.length()).point.p - c[2]).norm(), 1e-14);
}

TEST(RoundedPolygon, BadInputsThrow) {
  const auto o = down();
  EXPECT_THROW(Path::rounded_polygon(paper_corners(), 0.0, true, o), std::invalid_argument);
  EXPECT_THROW(Path::rounded_polygon(paper_corners(), -0.01, true, o), std::invalid_argument);
  EXPECT_THROW(Path::rounded_polygon(paper_corners(), 0.11, true, o), std::invalid_argument);  // 2r > 0.2
  auto two = paper_corners();
  two.resize(2);
  EXPECT_THROW(Path::rounded_polygon(two, 0.01, true, o), std::invalid_argument);
  auto rep = paper_corners();
  rep.insert(rep.begin() + 1, rep[1]);
  EXPECT_THROW(Path::rounded_polygon(rep, 0.01, true, o), std::invalid_argument);
}

// A corner on the straight line through its neighbours is no corner (a typing mistake): refused,
// naming it; all corners on one line reverse the path: refused too.
TEST(RoundedPolygon, CollinearCornersThrowNamingTheCorner) {
  const auto o = down();
  auto mid = paper_corners();
  mid.insert(mid.begin() + 1, Vector3(0.35, -0.1, -0.05));  // halfway along the first edge
  try {
    Path::rounded_polygon(mid, 0.01, true, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("corners[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  const std::vector<Vector3> line = {Vector3(0, 0, 0), Vector3(0.1, 0, 0), Vector3(0.3, 0, 0)};
  EXPECT_THROW(Path::rounded_polygon(line, 0.01, true, o), std::invalid_argument);
  EXPECT_THROW(Path::rounded_polygon(line, 0.01, false, o), std::invalid_argument);
}

TEST(Path, GapAndCornerThrow) {
  const auto o = down();
  const Vector3 a(0, 0, 0), b(0.1, 0, 0), c(0.1 + 1e-6, 0, 0), d(0.2, 0, 0), e(0.1, 0.1, 0);
  using Segs = std::vector<std::shared_ptr<const Segment>>;
  EXPECT_THROW(Path(Segs{std::make_shared<LineSegment>(a, b), std::make_shared<LineSegment>(c, d)}, o),
               std::invalid_argument);
  EXPECT_THROW(Path(Segs{std::make_shared<LineSegment>(a, b), std::make_shared<LineSegment>(b, e)}, o),
               std::invalid_argument);
  EXPECT_THROW(Path(Segs{}, o), std::invalid_argument);
  EXPECT_NO_THROW(Path(Segs{std::make_shared<LineSegment>(a, b), std::make_shared<LineSegment>(b, d)}, o));
  EXPECT_THROW(LineSegment(a, a), std::invalid_argument);
  // normal along start - centre
  EXPECT_THROW(ArcSegment(a, b, Vector3(1, 0, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(ArcSegment(a, b, Vector3(0, 0, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(ArcSegment(a, b, Vector3(0, 0, 1), 7.0), std::invalid_argument);
  const Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_THROW(ConstantOrientation{reflection}, std::invalid_argument);
}

// Each refusal names the argument at fault (the Python configuration maps it to its keys); the
// message (docs/errors.md quotes it) keeps its wording.
TEST(Path, BadInputsNameTheField) {
  const auto o = down();
  const Vector3 a(0, 0, 0), b(0.1, 0, 0), d(0.2, 0, 0), e(0.1, 0.1, 0);
  using Segs = std::vector<std::shared_ptr<const Segment>>;
  EXPECT_EQ(field_of([&] { LineSegment(a, a); }), "LineSegment.end");
  EXPECT_EQ(field_of([&] { LineSegment(Vector3(std::nan(""), 0, 0), b); }), "LineSegment.start");
  EXPECT_EQ(field_of([&] { ArcSegment(a, b, Vector3(0, 0, 1), 7.0); }), "ArcSegment.angle");
  EXPECT_EQ(field_of([&] { ArcSegment(a, b, Vector3(1, 0, 0), 1.0); }), "ArcSegment.normal");
  EXPECT_EQ(field_of([&] { ArcSegment(a, a, Vector3(0, 0, 1), 1.0); }), "ArcSegment.start");
  EXPECT_EQ(field_of([&] { ArcSegment::through(a, b, d); }), "ArcSegment.through.via");
  const Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_EQ(field_of([&] { ConstantOrientation{reflection}; }), "ConstantOrientation.R");
  EXPECT_EQ(field_of([&] { InterpolatedOrientation({0.0, 0.1}, {Matrix3::Identity(), reflection}); }),
            "InterpolatedOrientation.keys[1].R");
  EXPECT_EQ(
      field_of([&] { InterpolatedOrientation({0.1, 0.1}, {Matrix3::Identity(), Matrix3::Identity()}); }),
      "InterpolatedOrientation.keys[1]");
  EXPECT_EQ(field_of([&] { InterpolatedOrientation({-0.1}, {Matrix3::Identity()}); }),
            "InterpolatedOrientation.keys[0].s");
  // Keys beyond the end of the path: refused where the orientation meets the path.
  const auto past_end = std::make_shared<InterpolatedOrientation>(
      std::vector<double>{0.0, 5.0}, std::vector<Matrix3>{Matrix3::Identity(), Matrix3::Identity()});
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), 0.01, true, past_end); }),
            "InterpolatedOrientation.keys[1].s");
  EXPECT_EQ(
      field_of([&] { Path::rounded_polygon(paper_corners(), 0.01, true, o).with_orientation(past_end); }),
      "InterpolatedOrientation.keys[1].s");
  EXPECT_EQ(field_of([&] { Path(Segs{}, o); }), "Path.segments");
  EXPECT_EQ(field_of([&] {
              Path(Segs{std::make_shared<LineSegment>(a, b), std::make_shared<LineSegment>(b, e)}, o);
            }),
            "Path.segments[1]");
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), 0.0, true, o); }),
            "rounded_polygon.corner_radius");
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), 0.11, true, o); }),
            "rounded_polygon.corner_radius");
  auto rep = paper_corners();
  rep.insert(rep.begin() + 1, rep[1]);
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(rep, 0.01, true, o); }), "rounded_polygon.corners[2]");
  const std::vector<Vector3> pts = {a, b, e, Vector3(0.2, 0.1, 0)};
  EXPECT_EQ(field_of([&] { tetraj::blend_waypoints(pts, {0.01, -1.0}, false); }), "blend_waypoints.radii[1]");
  EXPECT_EQ(field_of([&] { tetraj::blend_waypoints(pts, std::vector<double>{0.01}, false); }),
            "blend_waypoints.radii");
  EXPECT_EQ(field_of([&] { Path::from_waypoints(pts, {0.01, 0.0}, false, o); }), "from_waypoints.radii[1]");
  // One radius for every corner: named as such.
  EXPECT_EQ(field_of([&] { Path::from_waypoints(pts, -0.01, false, o); }), "from_waypoints.radius");
  EXPECT_EQ(field_of([&] { tetraj::blend_waypoints(pts, 0.5, false); }), "blend_waypoints.radius");
  try {
    Path::from_waypoints(pts, 0.5, false, o);
    ADD_FAILURE() << "a radius of 0.5 m fits nowhere on this polyline";
  } catch (const tetraj::InputError& err) {
    EXPECT_EQ(std::string(err.what())
                  .rfind("from_waypoints.radius: 0.5 m does not fit on the edge points[0] -> "
                         "points[1] (length 0.1 m",
                         0),
              0u)
        << err.what();
    EXPECT_EQ(err.detail().rfind("0.5 m does not fit on the edge", 0), 0u) << err.detail();
  }
  // what() is "field: detail".
  try {
    ArcSegment(a, b, Vector3(0, 0, 1), 7.0);
  } catch (const tetraj::InputError& err) {
    EXPECT_STREQ(err.what(), "ArcSegment.angle: expected in (0, 2 pi] rad, got 7");
    EXPECT_EQ(err.detail(), "expected in (0, 2 pi] rad, got 7");
  }
}

// Leads as segments: the seam's start / end point and tangent, else a refusal naming the lead; a length
// lead is the line of the explicit form (the same path).
TEST(Path, LeadSegmentsMeetTheSeamTangentially) {
  using Segs = std::vector<std::shared_ptr<const Segment>>;
  const Path seam(Segs{std::make_shared<LineSegment>(Vector3(0, 0, 0), Vector3(0.1, 0, 0))}, down());
  const Path::Lead in = Segs{std::make_shared<LineSegment>(Vector3(-0.02, 0, 0), Vector3(0, 0, 0))};
  const Path::Lead out = Segs{std::make_shared<LineSegment>(Vector3(0.1, 0, 0), Vector3(0.13, 0, 0))};
  const Path led = seam.with_leads(in, out);
  EXPECT_DOUBLE_EQ(led.seam_begin(), 0.02);
  EXPECT_NEAR(led.seam_end(), 0.12, 1e-15);
  EXPECT_EQ(led.num_segments(), 3);
  const Path by_length = seam.with_leads(0.02, 0.03);
  for (double s : {0.0, 0.01, 0.07, 0.13, 0.15})
    EXPECT_LT((led.eval(s).point.p - by_length.eval(s).point.p).norm(), 1e-15) << s;
  const Path::Lead gap = Segs{std::make_shared<LineSegment>(Vector3(-0.02, 0, 0), Vector3(-1e-8, 0, 0))};
  const Path::Lead kink = Segs{std::make_shared<LineSegment>(Vector3(-0.02, -0.01, 0), Vector3(0, 0, 0))};
  const Path::Lead gap_out = Segs{std::make_shared<LineSegment>(Vector3(0.1, 1e-8, 0), Vector3(0.1, 0.1, 0))};
  EXPECT_EQ(field_of([&] { seam.with_leads(gap, 0.0); }), "Path.lead_in");
  EXPECT_EQ(field_of([&] { seam.with_leads(kink, 0.0); }), "Path.lead_in");
  EXPECT_EQ(field_of([&] { seam.with_leads(0.0, gap_out); }), "Path.lead_out");
  EXPECT_EQ(field_of([&] { seam.with_leads(Segs{}, 0.0); }), "Path.lead_in");
  // a gap just inside the tolerance is accepted (the rule between a path's segments)
  const Path::Lead close = Segs{std::make_shared<LineSegment>(Vector3(-0.02, 0, 0), Vector3(-5e-10, 0, 0))};
  EXPECT_NO_THROW(seam.with_leads(close, 0.0));
}

TEST(ArcSegment, FollowsTheHeaderFormula) {
  const Vector3 C(1, 2, 3), start = C + Vector3(0, 0, 0.2), W(1, 0, 0);
  const ArcSegment arc(C, start, W, kPi / 3);
  EXPECT_NEAR(arc.length(), 0.2 * kPi / 3, 1e-15);
  const double u = 0.1, a = u / 0.2;
  const Vector3 U(0, 0, 1), V = W.cross(U);
  const auto pt = arc.eval(u);
  EXPECT_LT((pt.p - (C + 0.2 * (std::cos(a) * U + std::sin(a) * V))).norm(), 1e-15);
  EXPECT_LT((pt.dp - (-std::sin(a) * U + std::cos(a) * V)).norm(), 1e-14);
  EXPECT_LT((pt.ddp - (C - pt.p) / 0.04).norm(), 1e-12);
}

// ---- waypoint paths with per-corner blend radii ------------------------------------------------

// Independent closed forms for one corner: turn angle, tangent length, centre distance from the corner.
struct CornerForm {
  double turn, tangent, centre_dist;
};
CornerForm corner_form(const Vector3& prev, const Vector3& P, const Vector3& next, double r) {
  const Vector3 din = (P - prev).normalized(), dout = (next - P).normalized();
  const double turn = std::acos(std::clamp(din.dot(dout), -1.0, 1.0));
  return {turn, r * std::tan(turn / 2), r / std::cos(turn / 2)};
}

// A non-planar open polyline: a seam on the top of a box, over its edge and down a side.
std::vector<Vector3> seam_points() {
  return {Vector3(0.20, -0.10, 0.00), Vector3(0.40, -0.08, 0.00), Vector3(0.45, 0.05, 0.00),
          Vector3(0.45, 0.10, -0.10), Vector3(0.30, 0.15, -0.14)};
}
const std::vector<double> kSeamRadii = {0.03, 0.02, 0.04};

void expect_tangent_continuous(const Path& path) {
  for (int k = 1; k < path.num_segments(); ++k) {
    const double s = path.boundaries()[k];
    const auto l = path.eval_on(k - 1, s), r = path.eval_on(k, s);
    EXPECT_LT((l.point.p - r.point.p).norm(), 1e-13) << "joint " << k;
    EXPECT_LT((l.point.dp - r.point.dp).norm(), 1e-12) << "joint " << k;
  }
}

TEST(Waypoints, OpenNonPlanarLengthsTangencyAndArcs) {
  const auto pts = seam_points();
  const Path path = Path::from_waypoints(pts, kSeamRadii, false, down());
  ASSERT_EQ(path.num_segments(), 7);  // 4 lines + 3 arcs
  double expected = 0.0;
  for (size_t e = 0; e + 1 < pts.size(); ++e) expected += (pts[e + 1] - pts[e]).norm();
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    const CornerForm f = corner_form(pts[i - 1], pts[i], pts[i + 1], kSeamRadii[i - 1]);
    expected += -2 * f.tangent + kSeamRadii[i - 1] * f.turn;
    // segment 2i-1 is the arc of corner i
    const auto& arc = dynamic_cast<const ArcSegment&>(path.segment(static_cast<int>(2 * i - 1)));
    EXPECT_NEAR(arc.radius(), kSeamRadii[i - 1], 1e-14) << i;
    EXPECT_NEAR(arc.angle(), f.turn, 1e-13) << i;
    EXPECT_NEAR((arc.centre() - pts[i]).norm(), f.centre_dist, 1e-13) << i;
    // the arc lies in the plane of its two edges
    const Vector3 n = (pts[i] - pts[i - 1]).cross(pts[i + 1] - pts[i]).normalized();
    EXPECT_NEAR((arc.centre() - pts[i]).dot(n), 0.0, 1e-14) << i;
    EXPECT_LT(std::abs(std::abs(arc.normal().dot(n)) - 1.0), 1e-13) << i;
    // tangent points r tan(theta/2) from the corner on each edge
    const double s0 = path.boundaries()[2 * i - 1], s1 = path.boundaries()[2 * i];
    EXPECT_LT((path.eval(s0).point.p - (pts[i] - f.tangent * (pts[i] - pts[i - 1]).normalized())).norm(),
              1e-13);
    EXPECT_LT((path.eval(s1).point.p - (pts[i] + f.tangent * (pts[i + 1] - pts[i]).normalized())).norm(),
              1e-13);
    // waypoint_s: the middle of the arc, the point of the path closest to the corner
    EXPECT_NEAR(path.waypoint_s()[i], 0.5 * (s0 + s1), 1e-14);
    EXPECT_NEAR((path.eval(path.waypoint_s()[i]).point.p - pts[i]).norm(), f.centre_dist - kSeamRadii[i - 1],
                1e-13);
  }
  EXPECT_NEAR(path.length(), expected, 1e-13);
  EXPECT_LT((path.eval(0).point.p - pts.front()).norm(), 1e-15);
  EXPECT_LT((path.eval(path.length()).point.p - pts.back()).norm(), 1e-14);
  ASSERT_EQ(path.waypoint_s().size(), pts.size());
  EXPECT_EQ(path.waypoint_s().front(), 0.0);
  EXPECT_NEAR(path.waypoint_s().back(), path.length(), 1e-15);
  expect_tangent_continuous(path);
  // P', P'' against finite differences inside every segment
  const double h = 1e-4;
  for (int k = 0; k < path.num_segments(); ++k) {
    const double a = path.boundaries()[k], b = path.boundaries()[k + 1];
    for (int j = 1; j < 6; ++j) {
      const double s = a + (b - a) * j / 6.0;
      auto P = [&](double x) { return path.eval_on(k, x).point.p; };
      const Vector3 d1 = (-P(s + 2 * h) + 8 * P(s + h) - 8 * P(s - h) + P(s - 2 * h)) / (12 * h);
      const Vector3 d2 =
          (-P(s + 2 * h) + 16 * P(s + h) - 30 * P(s) + 16 * P(s - h) - P(s - 2 * h)) / (12 * h * h);
      const auto smp = path.eval_on(k, s);
      EXPECT_NEAR(smp.point.dp.norm(), 1.0, 1e-12);
      EXPECT_LT((smp.point.dp - d1).norm(), 1e-9) << k;
      EXPECT_LT((smp.point.ddp - d2).norm(), 1e-5) << k;
    }
  }
}

TEST(Waypoints, ClosedPerCornerRadii) {
  const std::vector<Vector3> pts = {Vector3(0.2, -0.1, 0.0), Vector3(0.45, -0.12, 0.02),
                                    Vector3(0.5, 0.05, 0.05), Vector3(0.35, 0.18, 0.03),
                                    Vector3(0.15, 0.08, -0.02)};
  const std::vector<double> radii = {0.01, 0.02, 0.03, 0.015, 0.025};
  const Path path = Path::from_waypoints(pts, radii, true, down());
  ASSERT_EQ(path.num_segments(), 10);
  double expected = 0.0;
  const size_t k = pts.size();
  for (size_t i = 0; i < k; ++i) {
    expected += (pts[(i + 1) % k] - pts[i]).norm();
    const CornerForm f = corner_form(pts[(i + k - 1) % k], pts[i], pts[(i + 1) % k], radii[i]);
    expected += -2 * f.tangent + radii[i] * f.turn;
  }
  EXPECT_NEAR(path.length(), expected, 1e-13);
  expect_tangent_continuous(path);
  // closed: the end meets the start with the same tangent; it starts after the tangent point of corner 0
  const CornerForm f0 = corner_form(pts[k - 1], pts[0], pts[1], radii[0]);
  EXPECT_LT((path.eval(0).point.p - (pts[0] + f0.tangent * (pts[1] - pts[0]).normalized())).norm(), 1e-14);
  EXPECT_LT((path.eval(path.length()).point.p - path.eval(0).point.p).norm(), 1e-13);
  EXPECT_LT((path.eval(path.length()).point.dp - path.eval(0).point.dp).norm(), 1e-12);
  const auto& last = dynamic_cast<const ArcSegment&>(path.segment(9));
  EXPECT_NEAR(last.radius(), radii[0], 1e-14);
  EXPECT_NEAR(path.waypoint_s()[0], path.length() - 0.5 * last.length(), 1e-14);
}

TEST(Waypoints, EqualRadiiReproduceRoundedPolygon) {
  const Path a = paper_path();
  const Path b = Path::from_waypoints(paper_corners(), std::vector<double>(4, kR), true, down());
  ASSERT_EQ(a.num_segments(), b.num_segments());
  for (int k = 0; k <= a.num_segments(); ++k) EXPECT_EQ(a.boundaries()[k], b.boundaries()[k]);
  for (double s = 0.0; s < a.length(); s += 0.013) {
    EXPECT_EQ(a.eval(s).point.p, b.eval(s).point.p);
    EXPECT_EQ(a.eval(s).point.ddp, b.eval(s).point.ddp);
  }
  EXPECT_EQ(a.waypoint_s(), b.waypoint_s());
}

TEST(Waypoints, StraightCornerTakesRadiusZero) {
  const std::vector<Vector3> pts = {Vector3(0, 0, 0), Vector3(0.1, 0, 0), Vector3(0.25, 0, 0),
                                    Vector3(0.25, 0.2, 0)};
  const Path path = Path::from_waypoints(pts, {0.0, 0.05}, false, down());
  ASSERT_EQ(path.num_segments(), 4);  // line, line (the straight corner splits them), arc, line
  EXPECT_NEAR(path.length(), 0.25 + 0.2 - 0.1 + kPi / 2 * 0.05, 1e-14);
  EXPECT_NEAR(path.waypoint_s()[1], 0.1, 1e-15);
  expect_tangent_continuous(path);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Waypoints, ErrorsNameTheWaypointAndTheNumbers) {
  const auto pts = seam_points();
  const auto o = down();
  std::string m = message_of([&] { Path::from_waypoints(pts, {0.03, 0.0, 0.04}, false, o); });
  EXPECT_NE(
      m.find("from_waypoints.radii[1]: expected > 0 m at points[2] [0.45, 0.05, 0], where the path turns by "
             "1.140208721 rad"),
      std::string::npos)
      << m;
  m = message_of([&] { Path::from_waypoints(pts, {0.03, 0.02}, false, o); });
  EXPECT_NE(m.find("one blend radius per corner, 3"), std::string::npos) << m;
  m = message_of([&] { Path::from_waypoints(pts, {0.03, -0.02, 0.04}, false, o); });
  EXPECT_NE(
      m.find("from_waypoints.radii[1]: expected a finite radius >= 0 m (corner at points[2]), got -0.02"),
      std::string::npos)
      << m;
  // points[1] -> points[2] is 0.1393 m long: radii 0.2 and 0.1 need far more
  m = message_of([&] { Path::from_waypoints(pts, {0.2, 0.1, 0.04}, false, o); });
  EXPECT_NE(m.find("do not fit on the edge points[1] -> points[2]"), std::string::npos) << m;
  EXPECT_NE(m.find("radii[0] = 0.2 m at points[1] needs r tan(theta/2)"), std::string::npos) << m;
  auto rep = pts;
  rep.insert(rep.begin() + 2, rep[2]);
  m = message_of([&] { Path::from_waypoints(rep, {0.01, 0.01, 0.01, 0.01}, false, o); });
  EXPECT_NE(m.find("points[2] and points[3] coincide"), std::string::npos) << m;
  const std::vector<Vector3> back = {Vector3(0, 0, 0), Vector3(0.1, 0, 0), Vector3(0.05, 0, 0)};
  m = message_of([&] { Path::from_waypoints(back, std::vector<double>{0.01}, false, o); });
  EXPECT_NE(m.find("reverses at points[1]"), std::string::npos) << m;
  m = message_of([&] { Path::rounded_polygon(paper_corners(), 0.11, true, o); });
  EXPECT_NE(m.find("rounded_polygon.corner_radius: 0.11 m does not fit on the edge corners[1] -> corners[2] "
                   "(length 0.2 m, the two arcs need 0.22 m"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("largest radius that fits is 0.1 m"), std::string::npos) << m;
}

// ---- arcs through three points ------------------------------------------------------------------

TEST(ArcThrough, CentreRadiusAngleAgainstTheCircle) {
  // A circle of radius 0.07 about C in a tilted plane spanned by the orthonormal e1, e2.
  const Vector3 C(0.3, -0.05, 0.1);
  const Vector3 e1 = Vector3(1, 1, 0).normalized(), e2 = Vector3(-1, 1, 1).normalized();
  const double rho = 0.07;
  auto on = [&](double a) { return Vector3(C + rho * (std::cos(a) * e1 + std::sin(a) * e2)); };
  for (const double span : {0.4, 2.0, 4.5}) {  // below and above a half circle
    const ArcSegment arc = ArcSegment::through(on(0.0), on(0.3 * span), on(span));
    EXPECT_LT((arc.centre() - C).norm(), 1e-13) << span;
    EXPECT_NEAR(arc.radius(), rho, 1e-14) << span;
    EXPECT_NEAR(arc.angle(), span, 1e-12) << span;
    EXPECT_NEAR(arc.length(), rho * span, 1e-13) << span;
    EXPECT_LT((arc.normal() - e1.cross(e2)).norm(), 1e-13) << span;
    EXPECT_LT((arc.eval(0).p - on(0.0)).norm(), 1e-14);
    EXPECT_LT((arc.eval(arc.length()).p - on(span)).norm(), 1e-13);
    EXPECT_LT((arc.eval(0.3 * arc.length()).p - on(0.3 * span)).norm(), 1e-13);  // passes through via
    EXPECT_LT((arc.eval(0).dp - e2).norm(), 1e-13);                              // counter-clockwise
  }
  // the other way round: the normal flips, the angle stays
  const ArcSegment back = ArcSegment::through(on(2.0), on(1.0), on(0.0));
  EXPECT_LT((back.normal() + e1.cross(e2)).norm(), 1e-13);
  EXPECT_NEAR(back.angle(), 2.0, 1e-12);
}

TEST(ArcThrough, CollinearOrCoincidentThrow) {
  const Vector3 a(0, 0, 0), b(0.1, 0, 0), c(0.2, 0, 0);
  std::string m = message_of([&] { ArcSegment::through(a, b, c); });
  EXPECT_NE(m.find("collinear"), std::string::npos) << m;
  m = message_of([&] { ArcSegment::through(a, a, c); });
  EXPECT_NE(m.find("3 distinct points"), std::string::npos) << m;
  m = message_of([&] { ArcSegment::through(a, b, a); });
  EXPECT_NE(m.find("|end - start| = 0 m"), std::string::npos) << m;
}

// ---- orientation interpolation ------------------------------------------------------------------

Vector3 vee(const Matrix3& W) { return Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2; }

TEST(InterpolatedOrientation, KeysAndDerivativesAgainstFiniteDifferences) {
  const std::vector<double> s = {0.05, 0.2, 0.32, 0.6};
  const std::vector<Matrix3> R = {tetraj::rpy(kPi, 0, 0), tetraj::rpy(kPi, 0.4, 0.1),
                                  tetraj::rpy(2.8, 0.5, -0.6), tetraj::rpy(kPi, -0.2, 0.3)};
  const InterpolatedOrientation o(s, R);
  for (size_t i = 0; i < s.size(); ++i) {
    const auto k = o.eval(s[i], 0);
    EXPECT_LT((k.R - R[i]).norm(), 1e-14) << i;
    EXPECT_LT(k.w1.norm(), 1e-14) << i;
    EXPECT_LT(k.w2.norm(), 1e-10) << i;
  }
  // constant outside the keys
  EXPECT_LT((o.eval(0.0, 0).R - R.front()).norm(), 1e-15);
  EXPECT_LT((o.eval(0.8, 0).R - R.back()).norm(), 1e-15);
  EXPECT_EQ(o.eval(0.8, 0).w1.norm(), 0.0);
  // omega' = vee(dR/ds R^T), omega'' = d omega'/ds by 5-point central differences (away from the keys,
  // where the pieces change)
  const double h = 1e-4;
  auto d5 = [&](auto f, double x) {
    using T = decltype(f(x));
    return T((-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h));
  };
  int checked = 0;
  for (double x = 0.051; x < 0.6; x += 0.0137) {
    bool near_key = false;
    for (const double k : s) near_key = near_key || std::abs(x - k) < 3 * h;
    if (near_key) continue;
    ++checked;
    const auto p = o.eval(x, 0);
    EXPECT_LT((p.R.transpose() * p.R - Matrix3::Identity()).norm(), 1e-14);
    const Matrix3 dR = d5([&](double y) { return Matrix3(o.eval(y, 0).R); }, x);
    EXPECT_LT((vee(dR * p.R.transpose()) - p.w1).norm(), 1e-8 * (1 + p.w1.norm())) << x;
    const Vector3 dw = d5([&](double y) { return Vector3(o.eval(y, 0).w1); }, x);
    EXPECT_LT((dw - p.w2).norm(), 1e-8 * (1 + p.w2.norm())) << x;
  }
  EXPECT_GT(checked, 30);
  // C2 at the keys: both one-sided limits are the key's values (R_i, 0, 0)
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    const auto l = o.eval(s[i] - 1e-12, 0), r = o.eval(s[i] + 1e-12, 0);
    EXPECT_LT((l.R - r.R).norm(), 1e-10);
    EXPECT_LT((l.w1 - r.w1).norm(), 1e-10);
    EXPECT_LT((l.w2 - r.w2).norm(), 1e-6);
  }
  // the rotation between keys i, i+1 is the shortest one: its angle is that of R_i^T R_i+1
  const auto ang = o.key_angles();
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const double c = std::clamp(((R[i].transpose() * R[i + 1]).trace() - 1) / 2, -1.0, 1.0);
    EXPECT_NEAR(ang[i], std::acos(c), 1e-12);
  }
}

TEST(InterpolatedOrientation, BadKeysThrow) {
  const Matrix3 I = Matrix3::Identity();
  std::string m = message_of([&] { InterpolatedOrientation({0.0, 0.1, 0.1}, {I, I, I}); });
  EXPECT_NE(
      m.find("InterpolatedOrientation.keys[2]: expected an arc length > s of key 1 = 0.1 m (key arc lengths "
             "must increase), got 0.1 m"),
      std::string::npos)
      << m;
  m = message_of([&] { InterpolatedOrientation({0.0, 0.1}, {I}); });
  EXPECT_NE(m.find("one rotation per key"), std::string::npos) << m;
  m = message_of([&] { InterpolatedOrientation({0.0, 0.1}, {I, tetraj::rot_z(kPi)}); });
  EXPECT_NE(
      m.find("InterpolatedOrientation.keys[1]: expected keys 0 and 1 less than pi - 1e-6 rad apart (the "
             "shortest rotation between them is ambiguous otherwise; insert an intermediate key), got "
             "3.141592654 rad"),
      std::string::npos)
      << m;
  m = message_of(
      [&] { InterpolatedOrientation({0.0, 0.1}, {I, Matrix3(Eigen::Vector3d(1, 1, -1).asDiagonal())}); });
  EXPECT_NE(
      m.find(
          "InterpolatedOrientation.keys[1].R: expected a rotation matrix (orthonormal to 1e-9, det +1), got "
          "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]"),
      std::string::npos)
      << m;
  EXPECT_THROW(InterpolatedOrientation({}, {}), std::invalid_argument);
}

// ---- continuity reports ---------------------------------------------------------------------------

TEST(TangentContinuity, ReportsAnglesGapsAndCurvatureJumps) {
  using Segs = std::vector<std::shared_ptr<const Segment>>;
  const Vector3 a(0, 0, 0), b(0.1, 0, 0), c(0.1, 0.1, 0), d(0.1 + 3e-6, 0.2, 0);
  const Segs segs{std::make_shared<LineSegment>(a, b), std::make_shared<LineSegment>(b, c),
                  std::make_shared<LineSegment>(Vector3(0.1, 0.1 + 0, 0), d)};
  const auto j = tetraj::tangent_continuity(segs);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].index, 0);
  EXPECT_NEAR(j[0].s, 0.1, 1e-15);
  EXPECT_NEAR(j[0].angle, kPi / 2, 1e-14);
  EXPECT_EQ(j[0].gap, 0.0);
  EXPECT_NEAR(j[1].angle, std::atan2(3e-6, 0.1), 1e-14);
  // a line into a tangent arc: angle 0, curvature jump 1/r
  const Path paper = paper_path();
  const auto jp = tetraj::tangent_continuity(paper.segments());
  ASSERT_EQ(jp.size(), 7u);
  for (const auto& x : jp) {
    EXPECT_LT(x.angle, 1e-12);
    EXPECT_LT(x.gap, 1e-15);
    EXPECT_NEAR(x.curvature_jump, 1 / kR, 1e-9);
  }
  // accepted(): the one test Path applies, at its two bounds and just beyond each.
  EXPECT_FALSE(tetraj::accepted(j[0]));
  EXPECT_FALSE(tetraj::accepted(j[1]));  // 3e-5 rad > 1e-6
  for (const auto& x : jp) EXPECT_TRUE(tetraj::accepted(x));
  tetraj::SegmentJoint edge;
  edge.gap = tetraj::kPathMaxGap;
  edge.angle = tetraj::kPathMaxTurn;
  EXPECT_TRUE(tetraj::accepted(edge));
  edge.gap = std::nextafter(tetraj::kPathMaxGap, 1.0);
  EXPECT_FALSE(tetraj::accepted(edge));
  edge.gap = 0.0;
  edge.angle = std::nextafter(tetraj::kPathMaxTurn, 1.0);
  EXPECT_FALSE(tetraj::accepted(edge));
  const std::string m = message_of([&] { Path(Segs{segs[0], segs[1]}, down()); });
  EXPECT_NE(
      m.find("Path.segments[1]: the tangent turns by 1.570796327 rad (90 deg) between segment 1 (line) and "
             "segment 2 (line) at s "
             "= 0.1 m (gap 0 m"),
      std::string::npos)
      << m;
}

TEST(Path, WithOrientationKeepsTheGeometry) {
  const Path a = paper_path();
  const auto o = std::make_shared<InterpolatedOrientation>(
      std::vector<double>{0.0, a.length()},
      std::vector<Matrix3>{down()->rotation(), tetraj::rot_x(kPi) * tetraj::rot_y(0.3)});
  const Path b = a.with_orientation(o);
  EXPECT_EQ(b.orientation().kind(), "interpolated");
  EXPECT_EQ(a.orientation().kind(), "constant");
  EXPECT_EQ(a.boundaries(), b.boundaries());
  EXPECT_EQ(a.waypoint_s(), b.waypoint_s());
  EXPECT_GT(b.eval(0.5).orientation.w1.norm(), 0.0);
}

}  // namespace

namespace {

// P''' of every segment of `path` against a 5-point central difference of P'' inside each segment.
void expect_third_derivative_matches(const Path& path) {
  const double h = 1e-5;
  int checked = 0;
  for (int k = 0; k < path.num_segments(); ++k) {
    const double a = path.boundaries()[k], b = path.boundaries()[k + 1];
    for (int j = 1; j < 10; ++j) {
      const double x = a + (b - a) * j / 10.0;
      auto dd = [&](double y) { return Vector3(path.eval_on(k, y).point.ddp); };
      const Vector3 fd = (-dd(x + 2 * h) + 8 * dd(x + h) - 8 * dd(x - h) + dd(x - 2 * h)) / (12 * h);
      const Vector3 d3 = path.eval_on(k, x).point.dddp;
      EXPECT_LT((fd - d3).norm(), 1e-6 * (1 + d3.norm()))
          << "segment " << k << " (" << path.segment(k).kind() << ") at " << x;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

}  // namespace

TEST(SmoothCorners, ThirdDerivativeOfArcsLinesAndClothoids) {
  expect_third_derivative_matches(paper_path());
  tetraj::CornerBlend g2;
  g2.kind = tetraj::CornerBlendKind::g2;
  expect_third_derivative_matches(Path::rounded_polygon(paper_corners(), kR, true, down(), g2));
}

TEST(SmoothCorners, G2BlendIsCurvatureContinuousAndReportsItsDeviation) {
  tetraj::CornerBlend g2;
  g2.kind = tetraj::CornerBlendKind::g2;
  g2.tolerance = 0.005;
  const Path p = Path::rounded_polygon(paper_corners(), 0.0, true, down(), g2);  // a tolerance, no radius
  ASSERT_EQ(p.num_segments(), 12);
  for (const auto& j : tetraj::tangent_continuity(p.segments())) {
    EXPECT_LT(j.gap, 1e-12);
    EXPECT_LT(j.angle, 1e-9);
    EXPECT_LT(j.curvature_jump, 1e-9);
  }
  ASSERT_EQ(p.corner_blends().size(), 4u);
  const std::vector<Vector3> c = paper_corners();
  for (const auto& info : p.corner_blends()) {
    EXPECT_EQ(info.kind, tetraj::CornerBlendKind::g2);
    EXPECT_NEAR(info.deviation, 0.005, 1e-15);
    // the middle of the pair (the waypoint's s) is at the deviation from the corner point
    const auto mid = p.eval(p.waypoint_s()[static_cast<size_t>(info.waypoint)]);
    EXPECT_NEAR((mid.point.p - c[static_cast<size_t>(info.waypoint)]).norm(), 0.005, 1e-12);
    EXPECT_NEAR(mid.point.ddp.norm(), info.max_curvature, 1e-9 * info.max_curvature);
  }
  // an arc has a curvature jump of 1/r at both ends
  bool jumps = false;
  for (const auto& j : tetraj::tangent_continuity(paper_path().segments()))
    jumps = jumps || std::abs(j.curvature_jump - 1.0 / kR) < 1e-9;
  EXPECT_TRUE(jumps);
}

TEST(SmoothCorners, BadBlendNamesTheField) {
  tetraj::CornerBlend bad;
  EXPECT_EQ(field_of([&] { (void)tetraj::from_string<tetraj::CornerBlendKind>("spline"); }),
            "CornerBlend.kind");
  bad.kind = tetraj::CornerBlendKind::g2;
  bad.tolerance = std::nan("");
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), kR, true, down(), bad); }),
            "CornerBlend.tolerance");
  bad.tolerance = 0.2;  // the blends would not fit on the edges (radius 0: none, sized by the tolerance)
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), 0.0, true, down(), bad); }),
            "CornerBlend.tolerance");
}

// A blend is sized by a radius or by the tolerance: both are refused naming the radius, neither at a
// real corner too; a tolerance alone gives every corner that deviation (an arc: r (1/cos(theta/2) - 1)).
TEST(SmoothCorners, RadiusOrTolerance) {
  tetraj::CornerBlend tol;
  tol.tolerance = 0.004;
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), kR, true, down(), tol); }),
            "rounded_polygon.corner_radius");
  EXPECT_EQ(field_of([&] { Path::rounded_polygon(paper_corners(), 0.0, true, down()); }),
            "rounded_polygon.corner_radius");
  const std::vector<Vector3> pts = {Vector3(0.3, 0, 0), Vector3(0.4, 0, 0), Vector3(0.4, 0.1, 0)};
  EXPECT_EQ(field_of([&] { Path::from_waypoints(pts, std::vector<double>{0.01}, false, down(), tol); }),
            "from_waypoints.radii");
  EXPECT_EQ(field_of([&] { Path::from_waypoints(pts, 0.01, false, down(), tol); }), "from_waypoints.radius");
  EXPECT_EQ(field_of([&] { Path::from_waypoints(pts, std::vector<double>{}, false, down()); }),
            "from_waypoints.radii");
  const Path polygon = Path::rounded_polygon(paper_corners(), 0.0, true, down(), tol);
  const Path open = Path::from_waypoints(pts, std::vector<double>{}, false, down(), tol);
  for (const Path* p : {&polygon, &open})
    for (const auto& c : p->corner_blends()) {
      const double r = 0.004 * std::cos(0.5 * c.turn) / (1.0 - std::cos(0.5 * c.turn));
      EXPECT_NEAR(c.deviation, 0.004, 1e-15);
      EXPECT_NEAR(1.0 / c.max_curvature, r, 1e-15);
    }
}

// JSON pose files go through the CSV's table builder: the same poses from both layouts (mm and deg
// converted), and a refusal naming the row by rows[i] and its line.
TEST(PoseFile, JsonLayoutsAndUnits) {
  const std::string csv = "x,y,z,roll,pitch,yaw\n0.3,0,0,3,0,0\n0.4,0,0,3,0,0.5\n0.4,0.1,0,3,0.1,0.5\n";
  const std::string arrays =
      "{\"units\": {\"length\": \"mm\", \"angle\": \"deg\"}, \"columns\": [\"x\", \"y\", \"z\", \"roll\", "
      "\"pitch\", \"yaw\"],\n\"rows\": [[300, 0, 0, 171.88733853924697, 0, 0],\n[400, 0, 0, "
      "171.88733853924697, 0, 28.64788975654116],\n[400, 100, 0, 171.88733853924697, 5.729577951308232, "
      "28.64788975654116]]}";
  const std::string objects =
      "[{\"x\": 0.3, \"y\": 0, \"z\": 0, \"roll\": 3, \"pitch\": 0, \"yaw\": 0},\n"
      " {\"x\": 0.4, \"y\": 0, \"z\": 0, \"roll\": 3, \"pitch\": 0, \"yaw\": 0.5},\n"
      " {\"x\": 0.4, \"y\": 0.1, \"z\": 0, \"roll\": 3, \"pitch\": 0.1, \"yaw\": 0.5}]";
  const tetraj::PoseTable ref = tetraj::parse_pose_csv(csv, "t.csv");
  for (const std::string* text : {&arrays, &objects}) {
    const tetraj::PoseTable t = tetraj::parse_pose_json(*text, "t.json");
    const std::string line = text == &arrays ? "4" : "3";  // (the arrays' rows start on line 2)
    ASSERT_EQ(t.rows.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_LT((t.rows[i].pose.p - ref.rows[i].pose.p).norm(), 1e-15);
      EXPECT_LT((t.rows[i].pose.R - ref.rows[i].pose.R).norm(), 1e-14);
    }
    EXPECT_EQ(t.rows[2].at, "rows[2], line " + line + " of t.json");
  }
  try {
    tetraj::parse_pose_json(
        "[{\"x\": 0, \"y\": 0, \"z\": 0, \"qw\": 1, \"qx\": 0, \"qy\": 0, \"qz\": 0},\n"
        " {\"x\": 1, \"y\": 0, \"z\": 0, \"qw\": 1, \"qx\": 0, \"qy\": 0, \"qz\": true}]",
        "t.json");
    FAIL() << "accepted";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "PoseFile.rows");
    EXPECT_EQ(e.detail(), "row 2 (rows[1], line 2 of t.json): qz expected a finite number, got 'true'");
  }
}

namespace {

// The InputError of f: "field: detail".
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const tetraj::InputError& e) {
    return e.field() + ": " + e.detail();
  }
  return "accepted";
}

}  // namespace

// Pose files as spreadsheets and people save them: a byte-order mark skipped, quoted cells, units
// declared in a comment (or by the caller), a column under two cases, an oversized or unprintable cell
// quoted cut and escaped on one line, millimetres read as metres.
TEST(PoseFile, AsPeopleSaveThem) {
  const std::string csv = "x,y,z,roll,pitch,yaw\n0.3,0,0,3,0,0\n0.4,0,0,3,0,0.5\n";
  const tetraj::PoseTable ref = tetraj::parse_pose_csv(csv, "t.csv");
  const std::string sheet =
      "\xEF\xBB\xBF# units: length = mm, angle = "
      "deg\r\n\"x\",\"y\",\"z\",\"roll\",\"pitch\",\"yaw\",\"note\"\r\n"
      "300,0,0,171.88733853924697,0,0,\"a, "
      "\"\"b\"\"\"\r\n400,0,0,171.88733853924697,0,28.64788975654116,\r\n";
  const tetraj::PoseTable t = tetraj::parse_pose_csv(sheet, "t.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_LT((t.rows[i].pose.p - ref.rows[i].pose.p).norm(), 1e-15);
    EXPECT_LT((t.rows[i].pose.R - ref.rows[i].pose.R).norm(), 1e-14);
  }
  const std::string mm = "x,y,z,roll,pitch,yaw\n300,0,0,3,0,0\n400,0,0,3,0,0.5\n";
  EXPECT_LT(
      (tetraj::parse_pose_csv(mm, "t.csv", tetraj::pose_units("mm", "")).rows[1].pose.p - ref.rows[1].pose.p)
          .norm(),
      1e-15);
  EXPECT_EQ(
      refusal([&] { tetraj::parse_pose_csv(mm, "t.csv"); }),
      "PoseFile.rows: row 1 (line 2 of t.csv): the point [300, 0, 0] is 300 m from the base (expected at "
      "most 10 m: millimetres? set path.units.length = \"mm\" (PoseUnits), or write \"# units: length = "
      "mm\" above the header)");
  EXPECT_EQ(
      refusal([&] { tetraj::parse_pose_csv(sheet, "t.csv", tetraj::pose_units("m", "")); }),
      "PoseUnits.length: expected the unit the file declares (\"mm\", units (line 1 of t.csv)) or none, "
      "got \"m\"");
  // the caller's unit names are the enums' (LengthUnit, AngleUnit): another name is refused
  EXPECT_EQ(refusal([] { tetraj::pose_units("cm", ""); }),
            "PoseUnits.length: expected \"m\" or \"mm\" (or \"\": as the file declares), got \"cm\"");
  EXPECT_EQ(refusal([] { tetraj::pose_units("", "grad"); }),
            "PoseUnits.angle: expected \"rad\" or \"deg\" (or \"\": as the file declares), got \"grad\"");
  EXPECT_EQ(tetraj::pose_units("mm", "deg").length, tetraj::LengthUnit::mm);
  EXPECT_FALSE(tetraj::pose_units("", "deg").length.has_value());
  EXPECT_EQ(
      refusal([&] { tetraj::parse_pose_csv("x,y,z,qw,qx,qy,qz,X\n", "t.csv"); }),
      "PoseFile.header: header (line 1 of t.csv): expected each column once (names are case-insensitive), "
      "got 'x' (column 1) and 'X' (column 8)");
  EXPECT_EQ(
      refusal([&] {
        tetraj::parse_pose_csv("x,y,z,roll,pitch,yaw\n0,1,2,3,4," + std::string(50, 'a') + "\n", "t.csv");
      }),
      "PoseFile.rows: row 1 (line 2 of t.csv): yaw expected a finite number, got '" + std::string(40, 'a') +
          "... (50 characters)'");
  EXPECT_EQ(
      refusal([] { tetraj::parse_pose_json("[1,\n\t\x01 2]", "t.json"); }),
      "PoseFile.json: t.json: line 2, column 2: not JSON: expected a value (an object, an array, a number, "
      "a string, true, false or null), got '\\x01 2]'");
  EXPECT_EQ(
      tetraj::parse_pose_json("\xEF\xBB\xBF[{\"x\": 0.3, \"y\": 0, \"z\": 0, \"roll\": 3, \"pitch\": 0, "
                              "\"yaw\": 0}, {\"x\": 0.4, \"y\": 0, \"z\": 0, \"roll\": 3, \"pitch\": 0, "
                              "\"yaw\": 0.5}]",
                              "t.json")
          .rows.size(),
      2u);
}
