// The build of wbmo that runs a campaign: part of the campaign's resume fingerprint.
//
// A campaign folder resumes only with the same build: ConfigHash covers, besides the config,
// robot and data (ProblemSource::Fingerprint) and the campaign spec, BuildInfo() below. Its
// "wbmo" entry is `git describe --always --dirty` of the source tree at build time (appended to
// the project version; the project version alone without git), so a rebuild from another commit,
// or from an edited tree, starts a new campaign instead of mixing two versions of the program in
// one results.json. The other entries are MuJoCo's and NLopt's versions (at run time: the
// libraries actually loaded), the build type, the compiler and whether sanitizers are on.
#pragma once

#include <nlohmann/json.hpp>

namespace wbmo::bench {

// {"wbmo": "0.1.0-g4df10a3-dirty", "mujoco": "2.2.2", "nlopt": "2.7.1",
//  "build_type": "Release", "compiler": "GNU 12.2.0", "sanitizers": false}
nlohmann::json BuildInfo();

}  // namespace wbmo::bench
