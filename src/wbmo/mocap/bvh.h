// Biovision hierarchy (BVH) motion files.
//
// HIERARCHY: ROOT / JOINT blocks with OFFSET (x y z, file units, in the parent's
// frame), CHANNELS (any number, any order of Xposition Yposition Zposition
// Xrotation Yrotation Zrotation) and "End Site" leaves; MOTION: "Frames: N",
// "Frame Time: dt" (s) and N lines of values (degrees for rotations).
//
// Forward kinematics per frame, parents before children:
//   local rotation  R_j = R_a1(v1) R_a2(v2) ...   in the order the channels are listed
//   local origin    t_j = OFFSET_j + (Xposition, Yposition, Zposition)
//   global          R_W_j = R_W_parent R_j,  p_W_j = p_W_parent + R_W_parent t_j
// then converted to wbmo's world: positions times `scale` (m per file unit) and, for
// a Y-up file, the axes permuted (x, y, z)_file -> (z, x, y)_wbmo (a proper rotation:
// file Y becomes Z up). Segments are the joints; an End Site becomes the point
// "end" of its joint (e.g. "Head/end").
//
// CMU skeleton (detected by its joint names, skeleton.h): defaults are Y up,
// scale 0.056444 m per unit (the CMU ASF length unit: 1/0.45 inch, so
// 0.0254 / 0.45 m) and the first frame dropped (the cgspeed conversion starts with a
// T-pose reference frame). Other skeletons: Y up, scale 1 (metres), nothing dropped,
// unless the options say otherwise.
#pragma once

#include <filesystem>
#include <string>

#include "wbmo/mocap/recording.h"

namespace wbmo::mocap {

inline constexpr double kCmuUnit = 0.0254 / 0.45;  // m per CMU BVH unit (~0.0564)

// Plausible ranges of a BVH file (issue #12); anything outside is an error naming the line.
// Frame Time is in [1 / kMaxFrameRate, 1] s; every joint stays within kMaxDistance (100 m) of
// the origin in every frame (after `scale`); rotations are within +-kMaxBvhAngle degrees.
inline constexpr int kMaxBvhDepth = 256;         // ROOT = level 1
inline constexpr long kMaxBvhFrames = 10000000;  // "Frames: N", N <= this
inline constexpr double kMaxBvhAngle = 3600.0;   // degrees (10 turns)

struct BvhOptions {
  double scale = 0.0;            // m per file unit; 0 = automatic (see above)
  std::string up_axis = "auto";  // "Y", "Z" or "auto" (= Y, the BVH convention)
  enum class DropFirst { kAuto, kYes, kNo };
  DropFirst drop_first_frame = DropFirst::kAuto;  // kAuto: yes for the CMU skeleton
};

// Throws wbmo::Error naming the file and line: truncated files, a joint without
// CHANNELS, unknown channels, a frame line with the wrong number of values, NaN/inf,
// a bad Frames / Frame Time line, a value outside the ranges above, nesting deeper than
// kMaxBvhDepth.
Recording ReadBvh(const std::filesystem::path& file, const BvhOptions& options = {});

}  // namespace wbmo::mocap
