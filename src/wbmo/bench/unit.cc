#include "wbmo/bench/unit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"

namespace wbmo::bench {
namespace fs = std::filesystem;
using nlohmann::json;

void ProblemSource::WriteArtifacts(const json&, const CampaignSpec&, const fs::path&, bool) const {}

// ---- Units ----------------------------------------------------------------------------------

std::string Unit::Id() const { return fmt::format("{}/{}/seed-{}", set, algorithm, seed); }

namespace {

bool SafeName(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::vector<Unit> MakeUnits(const CampaignSpec& spec, const std::vector<std::string>& sets,
                            const std::vector<std::string>& only_sets,
                            const std::vector<std::string>& only_algorithms) {
  for (const auto& s : only_sets)
    if (std::find(sets.begin(), sets.end(), s) == sets.end())
      throw Error(fmt::format("--only-sets: unknown set '{}' (sets: {})", s, Join(sets)));
  std::vector<std::string> names;
  for (const auto& a : spec.algorithms) names.push_back(a.name);
  for (const auto& a : only_algorithms)
    if (std::find(names.begin(), names.end(), a) == names.end())
      throw Error(
          fmt::format("--only-algorithms: unknown algorithm '{}' (campaign: {})", a, Join(names)));
  const auto keep = [](const std::vector<std::string>& filter, const std::string& name) {
    return filter.empty() || std::find(filter.begin(), filter.end(), name) != filter.end();
  };
  std::vector<Unit> units;
  int index = 0;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (!SafeName(sets[s]))
      throw Error(
          fmt::format("set name '{}' cannot name a file (letters, digits, _ - .)", sets[s]));
    for (std::size_t a = 0; a < spec.algorithms.size(); ++a) {
      const AlgorithmSpec& alg = spec.algorithms[a];
      for (std::uint64_t seed : alg.Seeds()) {
        Unit u;
        u.index = index++;
        u.set = sets[s];
        u.set_index = static_cast<int>(s);
        u.algorithm = alg.name;
        u.algorithm_index = static_cast<int>(a);
        u.seed = seed;
        u.budget = alg.budget;
        if (keep(only_sets, u.set) && keep(only_algorithms, u.algorithm)) units.push_back(u);
      }
    }
  }
  return units;
}


// ---- One unit -------------------------------------------------------------------------------

namespace {

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Row(const Vec& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(Finite(v[i]));
  return j;
}

json HistoryJson(const optim::History& h) {
  json f = json::array(), feasible = json::array(), g = json::array(), x = json::array();
  for (const auto& e : h.entries) {
    f.push_back(Finite(e.f));
    feasible.push_back(e.feasible ? 1 : 0);
    g.push_back(Row(e.g));
    x.push_back(Row(e.x));
  }
  return {{"variables", h.variable_names},
          {"constraints", h.constraint_names},
          {"f", f},
          {"feasible", feasible},
          {"g", g},
          {"x", x}};
}

}  // namespace

json RunUnit(const Unit& unit, const CampaignSpec& spec, const ProblemSource& source,
             optim::Problem& problem, const std::string& config_hash, const json& versions,
             const std::function<void()>& on_evaluation) {
  const AlgorithmSpec& alg = spec.Algorithm(unit.algorithm);
  optim::RunSpec rs;
  rs.algorithm = unit.algorithm;
  rs.set = unit.set;
  rs.x0 = source.StartPoint(unit.set);
  rs.options.budget = unit.budget;
  rs.options.seed = unit.seed;
  rs.options.initial_step = alg.initial_step;
  rs.options.xtol_rel = alg.xtol_rel;
  rs.options.ftol_rel = alg.ftol_rel;
  if (alg.sigma_tolerance) rs.options.sigma_tolerance = *alg.sigma_tolerance;
  rs.options.early_stop = alg.early_stop;
  rs.options.feasibility_tolerance = spec.feasibility_tolerance;
  if (on_evaluation)
    rs.options.on_evaluation = [&](const optim::HistoryEntry&, int) { on_evaluation(); };

  const auto t0 = std::chrono::steady_clock::now();
  optim::RunRecord run = optim::RunOptimizer(problem, rs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The run's record (optim::ResultJson) with the unit's own keys.
  json j = optim::ResultJson(problem, rs, run);
  j["id"] = unit.Id();
  j["label"] = alg.label;
  j["wall_seconds"] = wall;
  j["versions"] = versions;
  j["config_hash"] = config_hash;
  j["history"] = HistoryJson(run.history);
  return j;
}

}  // namespace wbmo::bench
