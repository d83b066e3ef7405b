// A motion-capture recording as wbmo sees it, whatever file it came from.
//
// World convention inside wbmo: right-handed, Z up, metres, seconds. Readers
// (mvnx.h, bvh.h) convert to it. A recording holds S named segments (rigid
// bodies of the skeleton) over F frames sampled uniformly at frame_rate Hz:
//   position[s]    (3 x F)  p_W_s, origin of segment s in the world, m
//   orientation[s] (4 x F)  q_W_s as (w, x, y, z), unit quaternion; the rotation
//                           from segment-local to world coordinates
//   com            (3 x F)  whole-body centre of mass from the file, or empty
// Each segment may carry named points fixed in it (local offsets, m), e.g. the
// MVNX <points> (pTopOfHand, jLeftWrist, ...) or a BVH "End Site" (named "end").
// A point is addressed as "Segment" (its origin) or "Segment/point".
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wbmo/common/error.h"
#include "wbmo/common/types.h"

namespace wbmo::mocap {

struct SegmentPoint {
  std::string name;
  Vec3 offset = Vec3::Zero();  // in the segment's local frame, m
};

struct Segment {
  std::string name;
  int parent = -1;  // index of the parent segment, -1 for a root
  int id = 0;       // the file's segment id (MVNX), 1-based position otherwise
  std::vector<SegmentPoint> points;
};

struct Recording {
  std::filesystem::path source;  // file it was read from
  std::string format;            // "mvnx" or "bvh"
  std::string version;           // MVNX version attribute ("3", "4"); empty for BVH
  std::string skeleton;          // detected skeleton: "xsens23", "cmu31" or "" (unknown)
  std::string label;             // subject label (MVNX) or file stem
  double frame_rate = 0.0;       // Hz, > 0: the rate the frames are timed at (time(), duration())
  double file_frame_rate = 0.0;  // Hz as the file states it; differs after OverrideFrameRate
  std::vector<Segment> segments;
  std::vector<Eigen::Matrix3Xd> position;     // [segment] 3 x F, m
  std::vector<Eigen::Matrix4Xd> orientation;  // [segment] 4 x F, (w, x, y, z)
  Eigen::Matrix3Xd com;                       // 3 x F, or 0 columns when the file has none

  int frames() const { return position.empty() ? 0 : static_cast<int>(position[0].cols()); }
  double duration() const { return frames() > 1 ? (frames() - 1) / frame_rate : 0.0; }  // s
  double time(int frame) const { return frame / frame_rate; }                           // s
  bool has_com() const { return com.cols() > 0; }
  bool frame_rate_overridden() const {
    return file_frame_rate > 0.0 && frame_rate != file_frame_rate;
  }

  // Index of a segment name; -1 when absent.
  int FindSegment(const std::string& name) const;
  // Names of all segments, comma-separated (for error messages).
  std::string SegmentList() const;
};

// A point of the skeleton resolved to indices: the origin of `segment` moved by
// `offset` in that segment's frame.
struct PointRef {
  int segment = -1;
  Vec3 offset = Vec3::Zero();
  std::string spec;  // as written: "LeftHand" or "LeftHand/pLeftBallHand"
};

// Resolves "Segment" or "Segment/point"; throws wbmo::Error at `where` listing the
// valid names when the segment or point does not exist.
PointRef ResolvePoint(const Recording& rec, const std::string& spec, const ErrorContext& where);

// p_W of a point at one frame: p_W_s + R_W_s offset (m).
Vec3 PointPosition(const Recording& rec, const PointRef& p, int frame);
// The same for all frames: 3 x F.
Eigen::Matrix3Xd PointTrajectory(const Recording& rec, const PointRef& p);

// Rotation of a segment at a frame (unit quaternion).
Quat SegmentOrientation(const Recording& rec, int segment, int frame);

// Applies the rigid transform p' = R p + t, q' = R q to every position, orientation and
// the CoM of the recording (R a rotation matrix).
void TransformRecording(Recording* rec, const Mat3& R, const Vec3& t);

// Largest frame rate OverrideFrameRate and the readers accept, Hz.
inline constexpr double kMaxFrameRate = 1000.0;
// Largest distance of a segment, point offset or centre of mass from the origin the readers
// and ValidateRecording accept, m (a capture volume is a few metres; 1e308 is an error).
inline constexpr double kMaxDistance = 100.0;

// Times the frames at `hz` instead of the rate the file states, for a file whose stated
// rate is wrong (e.g. captured at 60 Hz, labelled 120 Hz). Frames and poses stay as they
// are; every time stamp t = frame / hz is scaled by frame_rate / hz, so durations scale by
// that factor, speeds by its inverse and accelerations by its inverse squared.
// file_frame_rate keeps the file's rate. Throws wbmo::Error at `where` (the manifest key)
// unless hz is finite and in (0, kMaxFrameRate].
void OverrideFrameRate(Recording* rec, double hz, const ErrorContext& where);

// Frames [begin, end] (inclusive) of `rec` as a new recording.
Recording SliceRecording(const Recording& rec, int begin, int end);

// Checks sizes (every segment 3 x F and 4 x F, com 3 x F or empty), finiteness, positions and
// CoM within kMaxDistance, a frame rate in (0, kMaxFrameRate] and unit quaternions; throws
// wbmo::Error naming the source. Readers call it before returning.
void ValidateRecording(const Recording& rec);

}  // namespace wbmo::mocap
