#include "wbmo/bench/config.h"

#include "wbmo/bench/test_problem_source.h"
#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"

namespace wbmo::bench {

LoadedCampaign LoadCampaign(const std::filesystem::path& config) {
  const YamlMap root = YamlMap::LoadFile(config);
  LoadedCampaign out;
  if (root.Has("problem")) {
    out.source = ParseTestProblemSource(root.Map("problem"));
    out.spec = ParseCampaignSpec(root.Map("optimization"));
    root.Finish();
    return out;
  }
  out.source = LoadLiftBoxSource(config, &out.spec);
  return out;
}

}  // namespace wbmo::bench
