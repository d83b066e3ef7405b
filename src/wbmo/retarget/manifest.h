// The shipped demonstration set: data/demos/manifest.yaml.
//
//   demonstrations:
//     - id: r1                       # unique; paper Table I names (r1.., s1..)
//       file: ../cmu/13_29.bvh       # relative to the manifest
//       window: auto@33.0            # auto | auto@T | T0:T1 (mocap/lift.h)
//       group: straight              # straight (back straight, r) or bent (s)
//       max_foot_motion: 0.07        # optional: per-entry step limit (m), needs a note
//       roles: roles.yaml            # optional: skeleton roles file (mocap/skeleton.h)
//       frame_rate: 60               # optional: true capture rate (Hz), needs a note
//       note: why                    # optional text
// Each entry must select exactly one accepted lift window.
//
// frame_rate overrides the rate the file states, for recordings known to be timed wrongly
// (some public CMU conversions play at twice the capture rate). It must be a finite number
// in (0, 1000] Hz and come with a note giving the evidence. It is applied right after
// reading (mocap::OverrideFrameRate: the frames stay, every time stamp is rescaled), so
// window times (auto@T, T0:T1), lift detection and the demonstration's duration all use
// the corrected rate; the demonstration records both rates (frame_rate, file_frame_rate).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wbmo/mocap/lift.h"
#include "wbmo/retarget/demonstration.h"
#include "wbmo/retarget/retarget.h"

namespace wbmo::retarget {

struct ManifestEntry {
  std::string id;
  std::filesystem::path file;   // resolved against the manifest's folder
  std::string window = "auto";  // spec text
  std::string group;            // "straight" or "bent"
  std::filesystem::path roles;  // empty = the skeleton's defaults
  mocap::LiftOptions lift;      // defaults, with the entry's overrides
  double frame_rate = 0.0;      // Hz; 0 = the rate the file states
  std::string note;
  ErrorContext where;  // manifest file and line of the entry
};

struct Manifest {
  std::filesystem::path file;
  std::vector<ManifestEntry> entries;
  // Entry by id; throws wbmo::Error naming the manifest when absent.
  const ManifestEntry& at(const std::string& id) const;
};

// Strict: unknown keys, duplicate ids, a group other than straight/bent, a missing
// recording file, a malformed window or max_foot_motion without a note are errors
// naming the manifest file, line and key.
Manifest LoadManifest(const std::filesystem::path& file);

// The path of the shipped manifest in the source tree (data/demos/manifest.yaml).
std::filesystem::path DefaultManifestPath();

// The entry's recording: read, then timed at the entry's frame_rate when it gives one.
mocap::Recording ReadEntryRecording(const ManifestEntry& entry);

// The demonstration of one manifest entry: reads the recording (ReadEntryRecording),
// resolves the roles,
// selects its single lift window, retargets it to `robot` (Eq. 10) and sets id and
// group. This is what the experiment code calls. Throws wbmo::Error at the entry's
// line when the window selects no lift or several.
Demonstration MakeDemonstration(const ManifestEntry& entry, const RobotTargets& robot,
                                const RetargetOptions& options = {});

// The lift window an entry selects (without retargeting), checked as above.
mocap::LiftWindow SelectEntryWindow(const ManifestEntry& entry, const mocap::Recording& rec,
                                    const mocap::SkeletonRoles& roles);

}  // namespace wbmo::retarget
