#include "wbmo/bench/spec.h"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"

namespace wbmo::bench {
using nlohmann::json;

std::vector<std::uint64_t> AlgorithmSpec::Seeds() const {
  std::vector<std::uint64_t> seeds;
  for (int r = 0; r < runs; ++r) seeds.push_back(first_seed + static_cast<std::uint64_t>(r));
  return seeds;
}

json CampaignSpec::ResultDefiningJson() const {
  json algs = json::array();
  for (const auto& a : algorithms) {
    json j;
    j["name"] = a.name;
    j["budget"] = a.budget;
    j["runs"] = a.runs;
    j["first_seed"] = a.first_seed;
    j["initial_step"] = a.initial_step ? json(*a.initial_step) : json(nullptr);
    j["xtol_rel"] = a.xtol_rel ? json(*a.xtol_rel) : json(nullptr);
    j["ftol_rel"] = a.ftol_rel ? json(*a.ftol_rel) : json(nullptr);
    j["sigma_tolerance"] = a.sigma_tolerance ? json(*a.sigma_tolerance) : json(nullptr);
    j["early_stop"] = a.early_stop;
    algs.push_back(j);
  }
  return {{"algorithms", algs}, {"feasibility_tolerance", feasibility_tolerance}};
}

const AlgorithmSpec& CampaignSpec::Algorithm(const std::string& name) const {
  for (const auto& a : algorithms)
    if (a.name == name) return a;
  throw Error(fmt::format("the campaign has no algorithm '{}'", name));
}

CampaignSpec ParseCampaignSpec(const YamlMap& m) {
  CampaignSpec spec;
  spec.feasibility_tolerance =
      m.Has("feasibility_tolerance") ? m.GetInRange("feasibility_tolerance", 0.0, 1e3) : 0.0;
  spec.convergence_set = m.Get<std::string>("convergence_set", "");
  spec.trajectory_set = m.Get<std::string>("trajectory_set", "");
  spec.convergence_where = m.Where("convergence_set");
  spec.trajectory_where = m.Where("trajectory_set");
  const auto list = m.MapList("algorithms");
  if (list.empty()) m.Fail("algorithms", "expected at least one algorithm");
  std::set<std::string> seen;
  for (const YamlMap& a : list) {
    AlgorithmSpec s;
    s.name = a.Get<std::string>("name");
    try {
      (void)optim::MakeOptimizer(s.name);
    } catch (const Error& e) {
      a.Fail("name", e.what());
    }
    if (!seen.insert(s.name).second)
      a.Fail("name", fmt::format("algorithm '{}' is listed twice", s.name));
    s.label = a.Get<std::string>("label", s.name);
    // Read as double first: an integer beyond int's range is then "out of range", not a
    // conversion error.
    const auto count = [&](const char* key, int lo, int hi, int fallback, const char* what) {
      if (!a.Has(key)) return fallback;
      const double v = a.Get<double>(key);
      if (!(v >= lo && v <= hi) || v != std::floor(v))
        a.Fail(key, fmt::format("expected an integer in [{}, {}] ({}), got {}", lo, hi, what,
                                a.Get<std::string>(key)));
      return static_cast<int>(v);
    };
    if (!a.Has("budget")) (void)a.Get<int>("budget");  // the loader's "missing key" error
    s.budget = count("budget", 1, kMaxBudget, 0, "K, evaluations per run");
    s.runs = count("runs", 1, kMaxRuns, 1, "seeds");
    const int first = count("first_seed", 0, kMaxFirstSeed, 1, "the first seed");
    s.first_seed = static_cast<std::uint64_t>(first);
    if (a.Has("initial_step")) s.initial_step = a.GetInRange("initial_step", 1e-12, 10.0);
    if (a.Has("xtol_rel")) s.xtol_rel = a.GetInRange("xtol_rel", 0.0, 1.0);
    if (a.Has("ftol_rel")) s.ftol_rel = a.GetInRange("ftol_rel", 0.0, 1.0);
    if (a.Has("sigma_tolerance")) s.sigma_tolerance = a.GetInRange("sigma_tolerance", 0.0, 1.0);
    s.early_stop = a.Get<bool>("early_stop", true);
    a.Finish();
    spec.algorithms.push_back(std::move(s));
  }
  m.Finish();
  return spec;
}


namespace {

// `where`: the key's config entry (file, line, optimization.<key>).
std::string KnownSet(const std::string& set, const std::vector<std::string>& sets,
                     const ErrorContext& where) {
  if (std::find(sets.begin(), sets.end(), set) == sets.end())
    Fail(where, "unknown set '{}' (sets: {})", set, fmt::join(sets, ", "));
  return set;
}

}  // namespace

std::string ConvergenceSet(const CampaignSpec& spec, const std::vector<std::string>& sets) {
  if (!spec.convergence_set.empty())
    return KnownSet(spec.convergence_set, sets, spec.convergence_where);
  return sets.empty() ? std::string() : sets.front();
}

std::string TrajectorySet(const CampaignSpec& spec, const std::vector<std::string>& sets) {
  if (!spec.trajectory_set.empty())
    return KnownSet(spec.trajectory_set, sets, spec.trajectory_where);
  if (std::find(sets.begin(), sets.end(), "all") != sets.end()) return "all";
  return sets.empty() ? std::string() : sets.front();
}

}  // namespace wbmo::bench
