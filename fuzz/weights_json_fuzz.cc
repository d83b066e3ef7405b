// Weights as JSON. The `--weights` file reader of `wbmo rollout` is not a library function
// (apps/wbmo/rollout_cmd.cc); this fuzzes the library function nearest to it: the JSON text
// parsed as the reader does, then bench::WeightsOf, which reads named weights from a unit
// record (best_weights / initial_weights) for the campaign's artifacts.
#include <nlohmann/json.hpp>

#include "fuzz_target.h"
#include "wbmo/bench/lift_box_problem.h"

WBMO_FUZZ_TARGET(weights_json) {
  static const std::vector<std::string> names = {
      "waist_z[0]", "waist_z[1]", "waist_z[2]", "waist_z[3]", "waist_z[4]",
      "com_x[0]",   "com_x[1]",   "com_x[2]",   "com_x[3]",   "com_x[4]"};
  const nlohmann::json j =
      nlohmann::json::parse(wbmo::fuzz::AsText(data, size), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return 0;
  return wbmo::fuzz::AcceptOrReject([&] { (void)wbmo::bench::WeightsOf(j, names); });
}
