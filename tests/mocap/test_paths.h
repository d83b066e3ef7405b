// Paths of test inputs: the shipped CMU clips, the broken files and ../shared.
#pragma once

#include <filesystem>
#include <string>

namespace wbmo::test {

inline std::filesystem::path SourceDir() { return WBMO_SOURCE_DIR; }
inline std::filesystem::path CmuClip(const std::string& id) {
  return SourceDir() / "data" / "cmu" / (id + ".bvh");
}
// Subject 115's box lifts: Cmu115Clip(6) is data/cmu/115/115_06.bvh.
inline std::filesystem::path Cmu115Clip(int trial) {
  return SourceDir() / "data" / "cmu" / "115" / ("115_0" + std::to_string(trial) + ".bvh");
}
inline std::filesystem::path MocapData(const std::string& name) {
  return SourceDir() / "tests" / "data" / "mocap" / name;
}
// The real Xsens recording (development and CI only, never copied into the repo).
inline std::filesystem::path XsensKicking() {
  return SourceDir() / ".." / "shared" / "data" / "xsens" / "kicking-003.mvnx";
}

}  // namespace wbmo::test
