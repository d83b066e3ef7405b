#include "wbmo/retarget/manifest.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/data_dir.h"
#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"
#include "wbmo/mocap/reader.h"

namespace wbmo::retarget {

const ManifestEntry& Manifest::at(const std::string& id) const {
  for (const auto& e : entries)
    if (e.id == id) return e;
  std::string ids;
  for (const auto& e : entries) ids += (ids.empty() ? "" : ", ") + e.id;
  Fail({file.string(), 0, id}, "no demonstration '{}' in the manifest (ids: {})", id, ids);
}

std::filesystem::path DefaultManifestPath() {
  return DataPath("data/demos/manifest.yaml");
}

Manifest LoadManifest(const std::filesystem::path& file) {
  const YamlMap root = YamlMap::LoadFile(file);
  Manifest m;
  m.file = file;
  std::set<std::string> ids;
  for (const YamlMap& y : root.MapList("demonstrations")) {
    ManifestEntry e;
    e.where = y.Where();
    e.id = y.Get<std::string>("id");
    if (e.id.empty() || !ids.insert(e.id).second)
      y.Fail("id", "duplicate or empty id '" + e.id + "'");
    e.file = y.GetPath("file");
    if (!std::filesystem::exists(e.file)) y.Fail("file", "recording not found: " + e.file.string());
    if (std::filesystem::is_directory(e.file))
      y.Fail("file",
             "'" + e.file.string() + "' is a directory, expected a recording (.bvh, .mvnx)");
    e.window = y.Get<std::string>("window", std::string("auto"));
    mocap::ParseWindowSpec(e.window, y.Where("window"));
    e.group = y.Get<std::string>("group");
    if (e.group != "straight" && e.group != "bent")
      y.Fail("group", "expected straight or bent, got '" + e.group + "'");
    if (y.Has("roles")) e.roles = y.GetPath("roles");
    e.note = y.Get<std::string>("note", std::string());
    if (y.Has("max_foot_motion")) {
      e.lift.max_foot_motion = y.GetInRange("max_foot_motion", 0.001, 0.5);
      if (e.note.empty())
        y.Fail("max_foot_motion", "a per-entry step limit needs a 'note' saying why");
    }
    if (y.Has("frame_rate")) {
      e.frame_rate = y.Get<double>("frame_rate");
      if (!std::isfinite(e.frame_rate) || !(e.frame_rate > 0.0) ||
          e.frame_rate > mocap::kMaxFrameRate)
        y.Fail("frame_rate", fmt::format("expected a finite frame rate in (0, {}] Hz, got {}",
                                         mocap::kMaxFrameRate, e.frame_rate));
      if (e.note.empty())
        y.Fail("frame_rate", "a frame-rate override needs a 'note' giving the evidence");
    }
    y.Finish();
    m.entries.push_back(std::move(e));
  }
  root.Finish();
  if (m.entries.empty()) root.Fail("demonstrations", "the manifest lists no demonstration");
  return m;
}

mocap::LiftWindow SelectEntryWindow(const ManifestEntry& entry, const mocap::Recording& rec,
                                    const mocap::SkeletonRoles& roles) {
  ErrorContext where = entry.where;
  where.element = "demonstrations." + entry.id + ".window";
  const auto spec = mocap::ParseWindowSpec(entry.window, where);
  const auto lifts = mocap::SelectLifts(rec, roles, spec, entry.lift, where);
  if (lifts.size() != 1) {
    std::string list;
    for (const auto& w : lifts) list += "\n  " + w.Describe();
    Fail(where, "'{}' selects {} lifts in {}; choose one with auto@<seconds>:{}", entry.window,
         lifts.size(), entry.file.filename().string(), list);
  }
  return lifts[0];
}

mocap::Recording ReadEntryRecording(const ManifestEntry& entry) {
  mocap::Recording rec = mocap::ReadRecording(entry.file);
  if (entry.frame_rate > 0.0) {
    ErrorContext where = entry.where;
    where.element = "demonstrations." + entry.id + ".frame_rate";
    mocap::OverrideFrameRate(&rec, entry.frame_rate, where);
  }
  return rec;
}

Demonstration MakeDemonstration(const ManifestEntry& entry, const RobotTargets& robot,
                                const RetargetOptions& options) {
  const mocap::Recording rec = ReadEntryRecording(entry);
  const mocap::SkeletonRoles roles =
      entry.roles.empty() ? mocap::DefaultRoles(rec) : mocap::LoadRoles(rec, entry.roles);
  const mocap::LiftWindow w = SelectEntryWindow(entry, rec, roles);
  Demonstration d = Retarget(rec, roles, w, robot, options);
  d.id = entry.id;
  d.group = entry.group;
  d.frame_rate = rec.frame_rate;
  d.file_frame_rate = rec.file_frame_rate;
  return d;
}

}  // namespace wbmo::retarget
