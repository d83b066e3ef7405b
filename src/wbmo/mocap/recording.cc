#include "wbmo/mocap/recording.h"

#include <cmath>

#include "wbmo/common/error.h"

namespace wbmo::mocap {

int Recording::FindSegment(const std::string& name) const {
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (segments[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string Recording::SegmentList() const {
  std::string out;
  for (const auto& s : segments) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

PointRef ResolvePoint(const Recording& rec, const std::string& spec, const ErrorContext& where) {
  PointRef p;
  p.spec = spec;
  const auto slash = spec.find('/');
  const std::string seg = spec.substr(0, slash);
  p.segment = rec.FindSegment(seg);
  if (p.segment < 0)
    Fail(where, "no segment '{}' in {} (segments: {})", seg, rec.source.filename().string(),
         rec.SegmentList());
  if (slash == std::string::npos) return p;
  const std::string point = spec.substr(slash + 1);
  std::string names;
  for (const auto& pt : rec.segments[p.segment].points) {
    if (pt.name == point) {
      p.offset = pt.offset;
      return p;
    }
    names += (names.empty() ? "" : ", ") + pt.name;
  }
  Fail(where, "segment '{}' has no point '{}' (points: {})", seg, point,
       names.empty() ? "none" : names);
}

Quat SegmentOrientation(const Recording& rec, int segment, int frame) {
  const auto q = rec.orientation[segment].col(frame);
  return Quat(q(0), q(1), q(2), q(3));
}

Vec3 PointPosition(const Recording& rec, const PointRef& p, int frame) {
  const Vec3 origin = rec.position[p.segment].col(frame);
  if (p.offset.isZero(0.0)) return origin;
  return origin + SegmentOrientation(rec, p.segment, frame) * p.offset;
}

Eigen::Matrix3Xd PointTrajectory(const Recording& rec, const PointRef& p) {
  Eigen::Matrix3Xd out(3, rec.frames());
  for (int f = 0; f < rec.frames(); ++f) out.col(f) = PointPosition(rec, p, f);
  return out;
}

void TransformRecording(Recording* rec, const Mat3& R, const Vec3& t) {
  const Quat qR(R);
  for (std::size_t s = 0; s < rec->segments.size(); ++s) {
    auto& P = rec->position[s];
    P = (R * P).colwise() + t;
    auto& Q = rec->orientation[s];
    for (Eigen::Index f = 0; f < Q.cols(); ++f) {
      const Quat q = qR * Quat(Q(0, f), Q(1, f), Q(2, f), Q(3, f));
      Q.col(f) << q.w(), q.x(), q.y(), q.z();
    }
  }
  if (rec->has_com()) rec->com = (R * rec->com).colwise() + t;
}

void OverrideFrameRate(Recording* rec, double hz, const ErrorContext& where) {
  if (!std::isfinite(hz) || !(hz > 0.0) || hz > kMaxFrameRate)
    Fail(where, "frame rate must be a finite number of Hz in (0, {}], got {}", kMaxFrameRate, hz);
  if (!(rec->file_frame_rate > 0.0)) rec->file_frame_rate = rec->frame_rate;
  rec->frame_rate = hz;
}

Recording SliceRecording(const Recording& rec, int begin, int end) {
  if (begin < 0 || end >= rec.frames() || end < begin)
    Fail({rec.source.string(), 0, ""}, "frames {}..{} are not inside 0..{}", begin, end,
         rec.frames() - 1);
  Recording out = rec;
  const int n = end - begin + 1;
  for (std::size_t s = 0; s < rec.segments.size(); ++s) {
    out.position[s] = rec.position[s].middleCols(begin, n);
    out.orientation[s] = rec.orientation[s].middleCols(begin, n);
  }
  if (rec.has_com()) out.com = rec.com.middleCols(begin, n);
  return out;
}

void ValidateRecording(const Recording& rec) {
  const ErrorContext where{rec.source.string(), 0, ""};
  if (!(rec.frame_rate > 0.0 && rec.frame_rate <= kMaxFrameRate))
    Fail(where, "frame rate must be a number of Hz in (0, {}], got {}", kMaxFrameRate,
         rec.frame_rate);
  if (rec.segments.empty()) Fail(where, "recording has no segments");
  const std::size_t S = rec.segments.size();
  if (rec.position.size() != S || rec.orientation.size() != S)
    Fail(where, "internal: {} segments but {} position and {} orientation tracks", S,
         rec.position.size(), rec.orientation.size());
  const Eigen::Index F = rec.position[0].cols();
  if (F == 0) Fail(where, "recording has no frames");
  for (std::size_t s = 0; s < S; ++s) {
    const auto& name = rec.segments[s].name;
    if (rec.position[s].cols() != F || rec.orientation[s].cols() != F)
      Fail(where, "segment '{}' has {} positions and {} orientations, expected {} frames", name,
           rec.position[s].cols(), rec.orientation[s].cols(), F);
    if (!rec.position[s].allFinite()) Fail(where, "segment '{}': non-finite position", name);
    for (Eigen::Index f = 0; f < F; ++f)
      if (!(rec.position[s].col(f).stableNorm() <= kMaxDistance))
        Fail(where, "segment '{}', frame {}: position {:.3g} m from the origin (at most {} m)",
             name, f, rec.position[s].col(f).stableNorm(), kMaxDistance);
    for (Eigen::Index f = 0; f < F; ++f) {
      const double n = rec.orientation[s].col(f).norm();
      if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
        Fail(where, "segment '{}', frame {}: orientation is not a unit quaternion (norm {})", name,
             f, n);
    }
    const int parent = rec.segments[s].parent;
    if (parent >= static_cast<int>(S) || parent == static_cast<int>(s))
      Fail(where, "segment '{}': invalid parent index {}", name, parent);
  }
  if (rec.has_com() && rec.com.cols() != F)
    Fail(where, "centre of mass has {} frames, expected {}", rec.com.cols(), F);
  if (rec.has_com() && !rec.com.allFinite()) Fail(where, "non-finite centre of mass");
  for (Eigen::Index f = 0; f < rec.com.cols(); ++f)
    if (!(rec.com.col(f).stableNorm() <= kMaxDistance))
      Fail(where, "frame {}: centre of mass {:.3g} m from the origin (at most {} m)", f,
           rec.com.col(f).stableNorm(), kMaxDistance);
}

}  // namespace wbmo::mocap
