// Rounded-polygon paths against hand-computed geometry: lengths, tangent points, unit tangents,
// curvature 1/r towards the centre, finite differences of P; bad inputs throw invalid_argument.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tetraj/path.hpp"

namespace {

using tetraj::ArcSegment;
using tetraj::ConstantOrientation;
using tetraj::LineSegment;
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

}  // namespace
