// The experiment config loader (task::ParseLiftBoxConfig) on arbitrary YAML text, named as a
// file in configs/ so that its relative paths reach the shipped robot and data.
#include "fuzz_target.h"
#include "wbmo/common/yaml.h"
#include "wbmo/task/lift_box.h"

WBMO_FUZZ_TARGET(lift_box_config) {
  const std::string name = std::string(WBMO_SOURCE_DIR) + "/configs/fuzz_input.yaml";
  return wbmo::fuzz::AcceptOrReject([&] {
    (void)wbmo::task::ParseLiftBoxConfig(
        wbmo::YamlMap::LoadString(wbmo::fuzz::AsText(data, size), name));
  });
}
