#include "wbmo/bench/best_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "wbmo/bench/store.h"
#include "wbmo/common/error.h"

namespace wbmo::bench {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

bool IsFeasibleOf(const json& r, const std::string& set) {
  if (!r.is_object() || r.value("set", std::string()) != set) return false;
  const auto end = r.find("feasible_end");
  const auto f = r.find("F_star");
  return end != r.end() && end->is_boolean() && end->get<bool>() && f != r.end() &&
         f->is_number() && std::isfinite(f->get<double>());
}

std::string Join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

struct Records {
  std::vector<json> records;       // of the set
  std::vector<std::string> files;  // each record's file
  std::set<std::string> sets;      // every set with a record
  std::string where;               // what was read, for messages
};

// The unit files under units/<set>/, checked like the campaign's.
Records FromUnitFiles(const fs::path& units, const std::string& set) {
  Records r;
  r.where = (units / set).string();
  for (const auto& entry : fs::directory_iterator(units)) {
    if (entry.is_directory()) r.sets.insert(entry.path().filename().string());
  }
  std::error_code ec;
  if (!fs::is_directory(units / set, ec)) return r;
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(units / set))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      json record = ParseUnitRecord(ss.str(), file.string(), nullptr);
      if (record["set"] != set)
        Fail({file.string(), 0, "set"}, "the record is of set {}, not {}", record["set"].dump(),
             set);
      r.records.push_back(std::move(record));
      r.files.push_back(file.string());
    } catch (const Error& e) {
      std::fprintf(stderr, "wbmo: warning: left out: %s\n", e.what());
    }
  }
  return r;
}

// The units of results.json; a record of the set must have every key the choice reads.
Records FromResults(const fs::path& file, const std::string& set) {
  Records r;
  r.where = file.string();
  const json results = ReadJsonFile(file);
  if (!results.is_object() || !results.contains("units") || !results["units"].is_array())
    Fail({file.string(), 0, "units"}, "expected a list of unit records");
  const json& units = results["units"];
  for (std::size_t i = 0; i < units.size(); ++i) {
    const json& u = units[i];
    const std::string where = fmt::format("units[{}]", i);
    if (!u.is_object() || !u.contains("set") || !u["set"].is_string())
      Fail({file.string(), 0, where + ".set"}, "expected a unit record with its set");
    const std::string s = u["set"].get<std::string>();
    r.sets.insert(s);
    if (s != set) continue;
    const auto need = [&](const char* key, bool ok, const char* what) {
      if (!ok) Fail({file.string(), 0, where + "." + key}, "expected {}", what);
    };
    need("id", u.contains("id") && u["id"].is_string(), "a string");
    need("algorithm", u.contains("algorithm") && u["algorithm"].is_string(), "a string");
    need("seed",
         u.contains("seed") && (u["seed"].is_number_unsigned() ||
                                (u["seed"].is_number_integer() && u["seed"].get<long long>() >= 0)),
         "an integer >= 0");
    need("feasible_end", u.contains("feasible_end") && u["feasible_end"].is_boolean(),
         "true or false");
    need("F_star", u.contains("F_star") && (u["F_star"].is_number() || u["F_star"].is_null()),
         "a number or null");
    need("best_weights", u.contains("best_weights") && u["best_weights"].is_object(),
         "an object of numbers");
    r.records.push_back(u);
    r.files.push_back(file.string());
  }
  return r;
}

}  // namespace

std::optional<std::size_t> BestFeasibleRecord(const std::vector<json>& records,
                                              const std::string& set) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!IsFeasibleOf(records[i], set)) continue;
    if (!best) {
      best = i;
      continue;
    }
    const double f = records[i]["F_star"].get<double>();
    const double f_best = records[*best]["F_star"].get<double>();
    if (f < f_best || (f == f_best && records[i].value("id", std::string()) <
                                          records[*best].value("id", std::string())))
      best = i;
  }
  return best;
}

BestRun FindBestRun(const fs::path& campaign, const std::string& set) {
  std::error_code ec;
  const fs::path units = campaign / "units";
  const fs::path results = campaign / "results.json";
  Records r;
  if (fs::is_directory(units, ec)) {
    r = FromUnitFiles(units, set);
  } else if (fs::is_regular_file(results, ec)) {
    r = FromResults(results, set);
  } else {
    Fail({campaign.string(), 0, ""},
         "not a campaign folder (no units/ and no results.json; `wbmo benchmark --out` or "
         "`wbmo optimize --runs N --out` writes one)");
  }
  if (r.records.empty())
    Fail({r.where, 0, ""}, "no finished run of set {} (sets with runs: {})", set, Join(r.sets));
  BestRun best;
  best.runs = static_cast<int>(r.records.size());
  for (const json& record : r.records) best.feasible_runs += IsFeasibleOf(record, set) ? 1 : 0;
  const std::optional<std::size_t> i = BestFeasibleRecord(r.records, set);
  if (!i)
    Fail({r.where, 0, ""}, "no feasible run of set {}: all {} runs ended infeasible", set,
         best.runs);
  const json& record = r.records[*i];
  best.id = record["id"].get<std::string>();
  best.algorithm = record["algorithm"].get<std::string>();
  best.seed = record["seed"].get<std::uint64_t>();
  best.f_star = record["F_star"].get<double>();
  best.best_weights = record["best_weights"];
  best.file = r.files[*i];
  return best;
}

}  // namespace wbmo::bench
