// Weights as JSON: the one reader of named values (wbmo::ReadNamedValues, common/json.h)
// that `wbmo rollout --weights` and the campaign's artifacts use, on JSON text parsed as
// LoadJsonFile does.
#include <nlohmann/json.hpp>

#include "fuzz_target.h"
#include "wbmo/common/json.h"

WBMO_FUZZ_TARGET(weights_json) {
  static const std::vector<std::string> names = {
      "waist_z[0]", "waist_z[1]", "waist_z[2]", "waist_z[3]", "waist_z[4]",
      "com_x[0]",   "com_x[1]",   "com_x[2]",   "com_x[3]",   "com_x[4]"};
  return wbmo::fuzz::AcceptOrReject([&] {
    const nlohmann::json j = wbmo::ParseJson(wbmo::fuzz::AsText(data, size), "weights.json");
    (void)wbmo::ReadNamedValues(j, names, "weights.json");
  });
}
