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
    fail(field, expected("a length >= 0 [m] (0: no lead) or a list of segments", num(length)));
}

using Segments = std::vector<std::shared_ptr<const Segment>>;

// Explicit lead segments meet the seam at `end` (its start for the lead-in, its end for the lead-out):
// the same point (gap <= kPathMaxGap) and the same tangent (angle <= kPathMaxTurn), as a Path's joints.
void check_join(const Segments& lead, const PathPoint& end, bool in, const char* field) {
  const PathPoint p = in ? lead.back()->eval(lead.back()->length()) : lead.front()->eval(0.0);
  const std::string which =
      in ? "the lead-in to end at the seam's start " : "the lead-out to start at the seam's end ";
  const double gap = (p.p - end.p).norm();
  if (gap > kPathMaxGap)
    fail(field, "expected " + which + detail::vec(end.p) + " m (gap <= 1e-9 m), got " +
                    (in ? "an end at " : "a start at ") + detail::vec(p.p) + " m (gap " +
                    num(gap, kMessageDigits) + " m)");
  const double angle = std::atan2(p.dp.cross(end.dp).norm(), p.dp.dot(end.dp));
  if (angle > kPathMaxTurn)
    fail(field, "expected " + which + detail::vec(end.p) +
                    " m tangent to the seam (angle <= 1e-6 rad: a kink "
                    "needs infinite joint acceleration), got a turn of " +
                    num(angle, kMessageDigits) + " rad (" + num(angle * 180.0 / detail::kPi, kMessageDigits) +
                    " deg) from the lead's tangent " + detail::vec(p.dp) + " to the seam's " +
                    detail::vec(end.dp));
}

// The segments of a lead: a line of the given length along the seam's tangent at `end` (0: none), or the
// given segments, checked for their own joints (field "Path.lead_in[k]") and for the join to the seam.
Segments lead_segments(const Path::Lead& lead, const PathPoint& end, bool in, const char* field) {
  if (const double* length = std::get_if<double>(&lead)) {
    check_lead(*length, field);
    if (*length == 0.0) return {};
    const Vector3 far = in ? Vector3(end.p - *length * end.dp) : Vector3(end.p + *length * end.dp);
    return {in ? std::make_shared<LineSegment>(far, end.p) : std::make_shared<LineSegment>(end.p, far)};
  }
  const Segments& given = std::get<Segments>(lead);
  if (given.empty()) fail(field, "expected a length >= 0 [m] or at least one segment, got an empty list");
  for (size_t k = 0; k < given.size(); ++k)
    if (!given[k]) fail(std::string(field) + "[" + std::to_string(k) + "]", "expected a segment, got none");
  for (const SegmentJoint& j : tangent_continuity(given))
    if (!accepted(j)) detail::refuse_joint(given, j, field);
  check_join(given, end, in, field);
  return given;
}

double total_length(const Segments& segments) {
  double L = 0.0;
  for (const auto& segment : segments) L += segment->length();
  return L;
}

}  // namespace

Path Path::with_leads(const Lead& lead_in, const Lead& lead_out) const {
  const double L = length();
  const Segments in = lead_segments(lead_in, eval(0.0).point, true, "Path.lead_in");
  const Segments out_leads = lead_segments(lead_out, eval(L).point, false, "Path.lead_out");
  const double L_in = total_length(in);
  Segments segments = in;
  segments.insert(segments.end(), segments_.begin(), segments_.end());
  segments.insert(segments.end(), out_leads.begin(), out_leads.end());
  const int offset = static_cast<int>(in.size());
  const OrientationPoint start = held(*orientation_, 0.0, 0, "Path.lead_in");
  const OrientationPoint end = held(*orientation_, L, num_segments() - 1, "Path.lead_out");
  auto law = std::make_shared<LeadOrientation>(orientation_, L_in, L, offset, num_segments() - 1, start, end);
  Path out(std::move(segments), std::move(law));
  out.waypoint_s_ = waypoint_s_;
  for (double& s : out.waypoint_s_) s += L_in;
  out.corner_blends_ = corner_blends_;
  out.seam_begin_ = seam_begin_ + L_in;
  out.seam_end_ = seam_end() + L_in;
  return out;
}

}  // namespace tetraj
