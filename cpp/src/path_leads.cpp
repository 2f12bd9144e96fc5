/// @file path_leads.cpp
/// Path::with_leads (path.hpp): the seam with a lead-in and a lead-out line tangent to its ends.
#include <cmath>

#include "path_text.hpp"
#include "tetraj/path.hpp"

namespace tetraj {

using detail::expected;
using detail::fail;
using detail::kMessageDigits;
using detail::num;

namespace {

// The seam's orientation law shifted by the lead-in, held at the seam's end orientations on the leads.
class LeadOrientation final : public Orientation {
 public:
  LeadOrientation(std::shared_ptr<const Orientation> seam, double lead_in, double seam_length, int offset,
                  int last_segment, const OrientationPoint& start, const OrientationPoint& end)
      : seam_(std::move(seam)),
        lead_in_(lead_in),
        seam_length_(seam_length),
        offset_(offset),
        last_(last_segment),
        start_(start),
        end_(end) {}
  OrientationPoint eval(double s, int segment) const override {
    const int k = segment - offset_;
    if (k < 0) return start_;
    if (k > last_) return end_;
    return seam_->eval(s - lead_in_, k);
  }
  std::string kind() const override { return seam_->kind(); }

 private:
  std::shared_ptr<const Orientation> seam_;
  double lead_in_, seam_length_;
  int offset_, last_;
  OrientationPoint start_, end_;
};

// The orientation held on a lead: R of the seam's end, at rest. Refuses an end where the tool turns.
OrientationPoint held(const Orientation& law, double s, int segment, const char* field) {
  OrientationPoint p = law.eval(s, segment);
  if (p.w1.norm() > 1e-9)
    fail(field,
         "expected a seam end where the tool orientation is at rest (omega'(s) = 0) to hold it on the "
         "lead, got |omega'| = " +
             num(p.w1.norm(), kMessageDigits) + " rad/m at s = " + num(s, kMessageDigits) + " m");
  p.w1.setZero();
  p.w2.setZero();
  p.w3.setZero();
  return p;
}

void check_lead(double length, const char* field) {
  if (!(std::isfinite(length) && length >= 0.0))
    fail(field, expected("a length >= 0 [m] (0: no lead)", num(length)));
}

}  // namespace

Path Path::with_leads(double lead_in, double lead_out) const {
  check_lead(lead_in, "Path.lead_in");
  check_lead(lead_out, "Path.lead_out");
  const double L = length();
  const PathSample a = eval(0.0), b = eval(L);
  std::vector<std::shared_ptr<const Segment>> segments;
  if (lead_in > 0.0)
    segments.push_back(std::make_shared<LineSegment>(a.point.p - lead_in * a.point.dp, a.point.p));
  segments.insert(segments.end(), segments_.begin(), segments_.end());
  if (lead_out > 0.0)
    segments.push_back(std::make_shared<LineSegment>(b.point.p, b.point.p + lead_out * b.point.dp));
  const int offset = lead_in > 0.0 ? 1 : 0;
  const OrientationPoint start = held(*orientation_, 0.0, 0, "Path.lead_in");
  const OrientationPoint end = held(*orientation_, L, num_segments() - 1, "Path.lead_out");
  auto law =
      std::make_shared<LeadOrientation>(orientation_, lead_in, L, offset, num_segments() - 1, start, end);
  Path out(std::move(segments), std::move(law));
  out.waypoint_s_ = waypoint_s_;
  for (double& s : out.waypoint_s_) s += lead_in;
  out.corner_blends_ = corner_blends_;
  out.seam_begin_ = seam_begin_ + lead_in;
  out.seam_end_ = seam_end() + lead_in;
  return out;
}

}  // namespace tetraj
