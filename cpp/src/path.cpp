#include "tetraj/path.hpp"

#include <algorithm>
#include <cmath>

#include "path_text.hpp"

namespace tetraj {

using detail::fail;
using detail::kOptionDigits;
using detail::kPi;
using detail::num;

namespace {

// The keys of an interpolated orientation lie on the path: s in [0, length].
void check_keys_on_path(const Orientation& orientation, double length) {
  const auto* keyed = dynamic_cast<const InterpolatedOrientation*>(&orientation);
  if (!keyed) return;
  const std::vector<double>& s = keyed->key_s();
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] > length + 1e-9)
      fail("InterpolatedOrientation.keys[" + std::to_string(i) + "].s",
           "expected an arc length in [0, " + num(length, kOptionDigits) + "] m (the path's length), got " +
               num(s[i]));
}

}  // namespace

namespace detail {

// The refusal of a joint that !accepted(j): a gap or a turn between segments k and k+1 of `list`.
[[noreturn]] void refuse_joint(const std::vector<std::shared_ptr<const Segment>>& segments,
                               const SegmentJoint& j, const std::string& list) {
  const size_t k = static_cast<size_t>(j.index);
  // (printed labels are 1-based, as in every other message and in `tetraj check`; the field keeps
  // the 0-based index of the argument list)
  const std::string field = list + "[" + std::to_string(k + 1) + "]";
  const std::string names = "segment " + std::to_string(k + 1) + " (" + segments[k]->kind() +
                            ") and segment " + std::to_string(k + 2) + " (" + segments[k + 1]->kind() + ")";
  if (j.gap > kPathMaxGap) {
    const Vector3 a = segments[k]->eval(segments[k]->length()).p, b = segments[k + 1]->eval(0.0).p;
    fail(field, "segment " + std::to_string(k + 1) + " ends at " + detail::vec(a) + " but segment " +
                    std::to_string(k + 2) + " starts at " + detail::vec(b) + " (gap " +
                    num(j.gap, kOptionDigits) + " m, expected <= 1e-9 m; joint " + names +
                    ", tangent angle " + num(j.angle, kOptionDigits) + " rad)");
  }
  fail(field, "the tangent turns by " + num(j.angle, kOptionDigits) + " rad (" +
                  num(j.angle * 180.0 / kPi, kOptionDigits) + " deg) between " + names +
                  " at s = " + num(j.s, kOptionDigits) + " m (gap " + num(j.gap, kOptionDigits) +
                  " m; expected a tangent-continuous path, angle <= 1e-6 rad: a corner needs infinite "
                  "joint acceleration; round it, e.g. with waypoints and a blend radius > 0)");
}

}  // namespace detail

Path::Path(std::vector<std::shared_ptr<const Segment>> segments,
           std::shared_ptr<const Orientation> orientation)
    : segments_(std::move(segments)), orientation_(std::move(orientation)) {
  if (segments_.empty()) fail("Path.segments", "expected at least one segment, got none");
  if (!orientation_) fail("Path.orientation", "expected an orientation, got none");
  boundaries_.assign(1, 0.0);
  for (size_t k = 0; k < segments_.size(); ++k) {
    if (!segments_[k])
      fail("Path.segments[" + std::to_string(k) + "]", "segments[" + std::to_string(k) + "] is empty");
    boundaries_.push_back(boundaries_.back() + segments_[k]->length());
  }
  for (const SegmentJoint& j : tangent_continuity(segments_))
    if (!accepted(j)) detail::refuse_joint(segments_, j, "Path.segments");
  check_keys_on_path(*orientation_, length());
}

Path Path::blended(std::vector<std::shared_ptr<const Segment>> segments, std::vector<double> waypoint_s,
                   std::vector<CornerBlendInfo> corners, std::shared_ptr<const Orientation> orientation) {
  Path path(std::move(segments), std::move(orientation));
  path.waypoint_s_ = std::move(waypoint_s);
  path.corner_blends_ = std::move(corners);
  return path;
}

Path Path::with_orientation(std::shared_ptr<const Orientation> orientation) const {
  if (!orientation) fail("Path.with_orientation.orientation", "expected an orientation, got none");
  check_keys_on_path(*orientation, length());
  Path out = *this;
  out.orientation_ = std::move(orientation);
  return out;
}

int Path::segment_index(double s) const {
  const auto it = std::upper_bound(boundaries_.begin(), boundaries_.end() - 1, s);
  const int k = static_cast<int>(it - boundaries_.begin()) - 1;
  return std::clamp(k, 0, num_segments() - 1);
}

PathSample Path::eval_on(int segment, double s) const {
  if (segment < 0 || segment >= num_segments())
    fail("Path.eval_on.segment",
         detail::expected("in [0, " + std::to_string(num_segments() - 1) + "]", std::to_string(segment)));
  if (std::isnan(s)) fail("Path.eval_on.s", "expected an arc length [m], got nan");
  const size_t k = static_cast<size_t>(segment);
  const double u = std::clamp(s - boundaries_[k], 0.0, segments_[k]->length());
  PathSample out;
  out.s = boundaries_[k] + u;
  out.segment = segment;
  out.point = segments_[k]->eval(u);
  out.orientation = orientation_->eval(out.s, segment);
  return out;
}

}  // namespace tetraj
