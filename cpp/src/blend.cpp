#include "tetraj/blend.hpp"

#include <algorithm>
#include <cmath>

#include "path_text.hpp"
#include "tetraj/clothoid.hpp"
#include "tetraj/path.hpp"

namespace tetraj {

using detail::fail;
using detail::kOptionDigits;
using detail::kPi;
using detail::num;

namespace {

// A computed number of the blend's messages (a length, a turn, a scale).
std::string approx(double v) { return num(v, kOptionDigits); }

// The names of a blend's arguments in its errors: its points ("points", "corners") and, non-empty, the
// single radius of every corner ("radius", "corner_radius": radii then holds that one value).
struct BlendArgs {
  std::string points;
  std::string one_radius;
  bool straight_corners = true;  // false: a corner that does not turn is refused (a polygon's)
};

// The segments of a blended polyline, the arc length of each waypoint and the blended corners.
struct Blended {
  std::vector<std::shared_ptr<const Segment>> segments;
  std::vector<double> waypoint_s;
  std::vector<CornerBlendInfo> corners;
};

// The rounded polyline of blend_waypoints(), in stages: check the input, the edges, round each
// corner, check that the blends fit, assemble the segments. Its errors name the arguments (BlendArgs)
// without the entry point, which prefixes its own name once (blend_polyline()).
class Blend {
 public:
  Blend(const std::vector<Vector3>& corners, std::vector<double> radii, bool closed, BlendArgs args,
        const CornerBlend& blend)
      : blend_(blend),
        corners_(corners),
        radii_(std::move(radii)),
        closed_(closed),
        args_(std::move(args)),
        k_(static_cast<int>(corners.size())),
        edges_(closed ? k_ : k_ - 1) {}

  Blended run() {
    check_input();
    measure_edges();
    c_.assign(static_cast<size_t>(k_), Corner{});
    for (int i = 0; i < k_; ++i) {
      if (!closed_ && (i == 0 || i == k_ - 1)) continue;
      round_corner(i);
    }
    for (int e = 0; e < edges_; ++e) check_fit(e);
    Blended out;
    for (int e = 0; e < edges_; ++e) {
      const Corner& ci = c_[static_cast<size_t>((e + 1) % k_)];
      if (ci.rounded) out.corners.push_back(ci.info);
    }
    assemble(out);
    return out;
  }

 private:
  struct Corner {
    bool rounded = false;
    double radius = 0.0;
    double turn = 0.0;
    double tangent = 0.0;                               // distance from the corner to the tangent points
    Vector3 a, b;                                       // tangent points on the incoming and outgoing edges
    std::vector<std::shared_ptr<const Segment>> parts;  // the arc, or the two clothoids
    CornerBlendInfo info;
  };

  const Vector3& P(int i) const { return corners_[static_cast<size_t>(i)]; }
  std::string pt(int i) const { return args_.points + "[" + std::to_string(i) + "]"; }
  std::string at(int i) const { return pt(i) + " " + format_vector(P(i)); }
  bool one() const { return !args_.one_radius.empty(); }
  // Index into radii of corner i.
  int rix(int i) const { return closed_ ? i : i - 1; }
  std::string rname(int i) const {
    return one() ? args_.one_radius : "radii[" + std::to_string(rix(i)) + "]";
  }

  void check_input() {
    const int min_corners = closed_ ? 3 : 2;
    if (k_ < min_corners)
      fail(args_.points, "expected at least " + std::to_string(min_corners) +
                             (closed_ ? " (closed)" : " (open)") + ", got " + std::to_string(k_));
    const int num_corners = closed_ ? k_ : k_ - 2;
    check_radius_or_tolerance(num_corners);
    if (one()) radii_.assign(static_cast<size_t>(num_corners), radii_.at(0));
    if (static_cast<int>(radii_.size()) != num_corners)
      fail("radii", "expected one blend radius per corner, " + std::to_string(num_corners) +
                        (closed_ ? " (closed: one per point)"
                                 : " (open: one per inner point, " + pt(1) + ".." + pt(k_ - 2) + ")") +
                        ", got " +
                        (radii_.empty() ? std::string("none (or no radii and a corner_tolerance > 0 m)")
                                        : std::to_string(radii_.size())));
    for (int i = 0; i < k_; ++i)
      if (!P(i).allFinite()) fail(pt(i), pt(i) + " is not finite: " + format_vector(P(i)));
    for (size_t c = 0; c < radii_.size(); ++c) {
      const int i = closed_ ? static_cast<int>(c) : static_cast<int>(c) + 1;
      if (!(radii_[c] >= 0.0) || !std::isfinite(radii_[c]))
        fail(rname(i), "expected a finite radius >= 0 m" +
                           std::string(one() ? "" : " (corner at " + pt(i) + ")") + ", got " +
                           num(radii_[c]));
    }
  }

  // A blend is sized either by a radius or by the tolerance (its deviation from the corner), not both:
  // with a tolerance > 0 the single radius must be 0 (none given) and the list of radii empty; the
  // corners then get radius 0 (unused).
  void check_radius_or_tolerance(int num_corners) {
    if (!(blend_.tolerance > 0.0)) return;
    const bool given = one() ? radii_.at(0) != 0.0 : !radii_.empty();
    if (given)
      fail(one() ? args_.one_radius : "radii",
           "expected no radius with corner_tolerance = " + num(blend_.tolerance, kOptionDigits) +
               " m (a corner blend is sized either by a radius or by its deviation from the corner; "
               "remove one of them), got " +
               (one() ? num(radii_.at(0)) + " m" : std::to_string(radii_.size()) + " radii"));
    radii_.assign(static_cast<size_t>(num_corners), 0.0);
  }

  void measure_edges() {
    dir_.resize(static_cast<size_t>(edges_));
    len_.resize(static_cast<size_t>(edges_));
    for (int e = 0; e < edges_; ++e) {
      const Vector3 d = P((e + 1) % k_) - P(e);
      const size_t ue = static_cast<size_t>(e);
      len_[ue] = d.norm();
      if (!(len_[ue] > 1e-9))
        fail(pt((e + 1) % k_), pt(e) + " and " + pt((e + 1) % k_) + " coincide at " + format_vector(P(e)) +
                                   " (distance " + approx(len_[ue]) +
                                   " m, expected > 1e-9 m: remove the repeated point)");
      dir_[ue] = d / len_[ue];
    }
  }

  // Corner i joins edge i-1 (in) and edge i (out); rounded corners are 1..k-2 (open) or 0..k-1 (closed).
  void round_corner(int i) {
    const Vector3& din = dir_[static_cast<size_t>((i - 1 + edges_) % edges_)];
    const Vector3& dout = dir_[static_cast<size_t>(i % edges_)];
    const double turn = std::atan2(din.cross(dout).norm(), din.dot(dout));
    const double radius = radii_[static_cast<size_t>(rix(i))];
    Corner& ci = c_[static_cast<size_t>(i)];
    ci.turn = turn;
    ci.radius = radius;
    if (turn < 1e-9) {
      // Three collinear corners of a polygon: the middle one is no corner, most likely a typing
      // mistake. (A waypoint polyline may pass straight through a point, with radius 0.)
      if (!args_.straight_corners)
        fail(pt(i), at(i) + " is collinear with its neighbours " + pt((i - 1 + k_) % k_) + " and " +
                        pt((i + 1) % k_) + " (expected a turn of more than 1e-9 rad; remove the point)");
      return;  // collinear: no corner to round
    }
    if (turn > kPi - 1e-6)
      fail(pt(i), "the path reverses at " + at(i) + " (turn " + approx(turn) +
                      " rad, expected < pi - 1e-6: no arc can round it)");
    if (!(radius > 0.0) && !(blend_.tolerance > 0.0))
      fail(rname(i), "expected > 0 m at " + at(i) + ", where the path turns by " + approx(turn) +
                         " rad (a sharp corner needs infinite joint acceleration; 0 is allowed only where "
                         "the points are collinear; or no radius and a corner_tolerance > 0 m), got 0");
    ci.rounded = true;
    if (blend_.kind == CornerBlendKind::g2) {
      const double tangent = blend_.tolerance > 0.0 ? 0.0 : radius * std::tan(0.5 * turn);
      ClothoidCorner cc = clothoid_corner(P(i), din, dout, tangent, blend_.tolerance);
      ci.parts = {cc.first, cc.second};
      ci.info = cc.info;
    } else {
      round_with_arc(ci, P(i), din, dout);
    }
    ci.info.waypoint = i;
    ci.tangent = ci.info.tangent_length;
    ci.a = P(i) - ci.tangent * din;
    ci.b = P(i) + ci.tangent * dout;
  }

  // The tangent arc of corner ci (its radius, or the one whose deviation is the tolerance).
  void round_with_arc(Corner& ci, const Vector3& corner, const Vector3& din, const Vector3& dout) const {
    const double c = std::cos(0.5 * ci.turn);
    const double r = blend_.tolerance > 0.0 ? blend_.tolerance * c / (1.0 - c) : ci.radius;
    ci.radius = r;
    ci.info.kind = CornerBlendKind::arc;
    ci.info.turn = ci.turn;
    ci.info.tangent_length = r * std::tan(0.5 * ci.turn);
    ci.info.deviation = r * (1.0 / c - 1.0);
    ci.info.max_curvature = 1.0 / r;
    ci.info.length = r * ci.turn;
    const Vector3 a = corner - ci.info.tangent_length * din;
    const Vector3 inward = (dout - dout.dot(din) * din).normalized();
    ci.parts = {std::make_shared<ArcSegment>(a + r * inward, a, din.cross(dout), ci.turn)};
  }

  // The blends at both ends of edge e must fit on it.
  void check_fit(int e) const {
    const int e1 = (e + 1) % k_;
    const Corner& c0 = c_[static_cast<size_t>(e)];
    const Corner& c1 = c_[static_cast<size_t>(e1)];
    const double used = c0.tangent + c1.tangent;
    const double L = len_[static_cast<size_t>(e)];
    if (!(used > L + 1e-12)) return;
    const double f = L / used;  // scaling both radii by f makes them fit exactly
    const std::string edge = "the edge " + pt(e) + " -> " + pt(e1) + " (length " + approx(L) + " m";
    if (blend_.tolerance > 0.0)
      fail("CornerBlend.tolerance",
           num(blend_.tolerance) + " m does not fit on " + edge + ", the two blends need " + approx(used) +
               " m; the largest tolerance that fits is " + approx(f * blend_.tolerance) + " m)");
    if (one()) {
      const double r = c0.rounded ? c0.radius : c1.radius;
      // (the radius as given, exactly; the computed numbers with the digits that tell them apart)
      const std::string given = num(r);
      fail(args_.one_radius, given + " m does not fit on " + edge + ", the two arcs need " +
                                 detail::num_apart(used, approx(L)) + " m; the largest radius that fits is " +
                                 detail::num_apart(f * r, given) + " m)");
    }
    auto part = [&](const Corner& ci, int i) {
      return ci.rounded ? rname(i) + " = " + num(ci.radius) + " m at " + pt(i) +
                              " needs r tan(theta/2) = " + approx(ci.tangent) + " m (turn " +
                              approx(ci.turn) + " rad)"
                        : pt(i) + " needs 0 m";
    };
    // (Named after the larger of the two: the likelier mistake.)
    fail(rname(c0.tangent >= c1.tangent ? e : e1),
         "the blend radii do not fit on " + edge + "): " + part(c0, e) + ", " + part(c1, e1) + ", together " +
             detail::num_apart(used, approx(L)) + " m (expected <= the edge length; scaling these radii by " +
             approx(f) + " or less makes them fit)");
  }

  void assemble(Blended& out) const {
    double s = 0.0;
    out.waypoint_s.assign(static_cast<size_t>(k_), 0.0);
    for (int e = 0; e < edges_; ++e) {
      const int i = (e + 1) % k_;
      const Corner& ce = c_[static_cast<size_t>(e)];
      const Corner& next = c_[static_cast<size_t>(i)];
      const Vector3 from = ce.rounded ? ce.b : P(e);
      const Vector3 to = next.rounded ? next.a : P(i);
      if ((to - from).norm() > 1e-12) {
        out.segments.push_back(std::make_shared<LineSegment>(from, to));
        s += out.segments.back()->length();
      }
      if (next.rounded) {
        out.waypoint_s[static_cast<size_t>(i)] = s + 0.5 * next.info.length;  // the blends are symmetric
        for (const auto& part : next.parts) {
          out.segments.push_back(part);
          s += part->length();
        }
      } else if (i != 0) {
        out.waypoint_s[static_cast<size_t>(i)] = s;  // a straight corner, or the end of an open path
      }
    }
  }

  const CornerBlend blend_;
  const std::vector<Vector3>& corners_;
  std::vector<double> radii_;
  const bool closed_;
  const BlendArgs args_;
  const int k_, edges_;
  std::vector<Vector3> dir_;
  std::vector<double> len_;
  std::vector<Corner> c_;
};

// Blend(...).run() behind the public entry point `entry`: the CornerBlend is checked first, and the
// field of every other refusal gets the prefix "<entry>." (those of CornerBlend pass as they are).
Blended blend_polyline(const char* entry, const std::vector<Vector3>& points, std::vector<double> radii,
                       bool closed, BlendArgs args, const CornerBlend& how) {
  how.validate();
  try {
    return Blend(points, std::move(radii), closed, std::move(args), how).run();
  } catch (const InputError& e) {
    if (e.field().rfind("CornerBlend.", 0) == 0) throw;
    throw InputError(std::string(entry) + "." + e.field(), e.detail());
  }
}

}  // namespace

void CornerBlend::validate() const {
  check_named(kind, "CornerBlend.kind");
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    fail("CornerBlend.tolerance",
         "expected a finite deviation >= 0 m (0: sized by the radii), got " + num(tolerance));
}

std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points,
                                                            const std::vector<double>& radii, bool closed,
                                                            const CornerBlend& how) {
  return blend_polyline("blend_waypoints", points, radii, closed, {"points", ""}, how).segments;
}

std::vector<std::shared_ptr<const Segment>> blend_waypoints(const std::vector<Vector3>& points, double radius,
                                                            bool closed, const CornerBlend& how) {
  return blend_polyline("blend_waypoints", points, {radius}, closed, {"points", "radius"}, how).segments;
}

Path Path::from_waypoints(const std::vector<Vector3>& points, const std::vector<double>& radii, bool closed,
                          std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  Blended b = blend_polyline("from_waypoints", points, radii, closed, {"points", ""}, how);
  return blended(std::move(b.segments), std::move(b.waypoint_s), std::move(b.corners),
                 std::move(orientation));
}

Path Path::from_waypoints(const std::vector<Vector3>& points, double radius, bool closed,
                          std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  Blended b = blend_polyline("from_waypoints", points, {radius}, closed, {"points", "radius"}, how);
  return blended(std::move(b.segments), std::move(b.waypoint_s), std::move(b.corners),
                 std::move(orientation));
}

Path Path::rounded_polygon(const std::vector<Vector3>& corners, double radius, bool closed,
                           std::shared_ptr<const Orientation> orientation, const CornerBlend& how) {
  // Every corner of a polygon turns (collinear corners are refused), so its one radius must be > 0,
  // unless the blends are sized by the tolerance (radius 0: none given; both given: refused by Blend).
  how.validate();
  if (!(radius >= 0.0) || !std::isfinite(radius))
    fail("rounded_polygon.corner_radius", "expected a finite radius > 0 m, got " + num(radius));
  if (radius == 0.0 && !(how.tolerance > 0.0))
    fail("rounded_polygon.corner_radius",
         "expected a radius > 0 m or a corner_tolerance > 0 m, got neither (radius 0, tolerance 0)");
  Blended b =
      blend_polyline("rounded_polygon", corners, {radius}, closed, {"corners", "corner_radius", false}, how);
  return blended(std::move(b.segments), std::move(b.waypoint_s), std::move(b.corners),
                 std::move(orientation));
}

}  // namespace tetraj
