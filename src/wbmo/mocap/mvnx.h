// Xsens MVN export format (MVNX, XML), versions 3 and 4.
//
// What is read (everything else is skipped while streaming):
//   <mvnx version="3|4">
//     <subject label=".." frameRate="240" segmentCount="23">
//       <segments><segment label="Pelvis" id="1"><points><point label="jL5S1">
//                 <pos_s>x y z</pos_s> (m, in the segment frame)
//       <joints><joint><connector1>Parent/point</connector1>
//                      <connector2>Child/point</connector2>   -> the skeleton's parents
//       <frames><frame type="normal" ...>
//                 <orientation>  4 x S numbers, (w x y z) per segment in segment order
//                 <position>     3 x S numbers, m
//                 <centerOfMass> 3 numbers (version 4 may add velocity and acceleration:
//                                9 numbers, of which the first 3 are the position)
// Frames whose type is not "normal" (npose, tpose, tpose-isb, identity: calibration
// poses) are skipped. MVN's world frame is already Z up, metres, right-handed.
// The file is parsed in one streaming pass (xml_reader.h: libxml2, the declared encoding
// honoured, names and labels as UTF-8); only the numbers kept are stored.
#pragma once

#include <filesystem>

#include "wbmo/mocap/recording.h"

namespace wbmo::mocap {

// Throws wbmo::Error with file, line and element for malformed or truncated files,
// wrong value counts, NaN/inf, a missing frame rate, or no normal frame.
Recording ReadMvnx(const std::filesystem::path& file);

// Writes `rec` as MVNX version 4 with only normal frames. Numbers are written in
// their shortest exact decimal form, so ReadMvnx(WriteMvnx(rec)) reproduces every
// position, orientation, CoM, point offset, parent and the frame rate exactly.
// Joint labels are generated ("j" + child segment name); the frame "time" attribute
// is round(1000 f / frame_rate) ms.
void WriteMvnx(const std::filesystem::path& file, const Recording& rec);

}  // namespace wbmo::mocap
