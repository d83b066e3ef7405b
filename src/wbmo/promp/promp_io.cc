#include "wbmo/promp/promp_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include <Eigen/Eigenvalues>

#include "wbmo/common/error.h"
#include "wbmo/common/json.h"

namespace wbmo::promp {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "wbmo-promp";
constexpr int kVersion = 1;

// Strict accessors: every error names the file and the key.
class JsonReader {
 public:
  JsonReader(const json& j, std::string source) : j_(j), source_(std::move(source)) {
    if (!j_.is_object()) Fail({source_, 0, ""}, "expected a JSON object at the top level");
  }

  const json& Require(const std::string& key) {
    used_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) Fail({source_, 0, key}, "missing key");
    return *it;
  }

  double Number(const json& v, const std::string& key) const {
    if (!v.is_number()) Fail({source_, 0, key}, "expected a finite number, got {}", Describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail({source_, 0, key}, "expected a finite number, got {}", x);
    return x;
  }

  double Number(const std::string& key) { return Number(Require(key), key); }

  long Integer(const json& v, const std::string& key) const {
    if (!v.is_number_integer()) Fail({source_, 0, key}, "expected an integer, got {}", Describe(v));
    return v.get<long>();
  }

  // A vector whose entries lie in [-limit, limit].
  Vec Vector(const json& v, const std::string& key, Eigen::Index size, double limit) const {
    const Vec out = Vector(v, key, size);
    for (Eigen::Index i = 0; i < size; ++i)
      if (std::abs(out[i]) > limit)
        Fail({source_, 0, fmt::format("{}[{}]", key, i)}, "{:g} is outside [{:g}, {:g}]", out[i],
             -limit, limit);
    return out;
  }

  Vec Vector(const json& v, const std::string& key, Eigen::Index size) const {
    if (!v.is_array()) Fail({source_, 0, key}, "expected an array, got {}", Describe(v));
    if (static_cast<Eigen::Index>(v.size()) != size)
      Fail({source_, 0, key}, "expected {} numbers, got {}", size, v.size());
    Vec out(size);
    for (Eigen::Index i = 0; i < size; ++i)
      out[i] = Number(v[static_cast<std::size_t>(i)], fmt::format("{}[{}]", key, i));
    return out;
  }

  void Finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) Fail({source_, 0, it.key()}, "unknown key");
  }

  const std::string& source() const { return source_; }

  static std::string Describe(const json& v) {
    if (v.is_null()) return "null (NaN or infinity are not valid numbers)";
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return fmt::format("{} '{}'", v.type_name(), s);
  }

 private:
  const json& j_;
  std::string source_;
  std::set<std::string> used_;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

nlohmann::json ToJson(const ProMP& promp) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["basis"] = {{"n_bf", promp.num_basis()}, {"width", promp.basis().width()}};
  j["trajectories"] = promp.names();
  j["duration"] = promp.duration();
  j["n_demos"] = promp.num_demos();
  j["mu_w"] = std::vector<double>(promp.mean().data(), promp.mean().data() + promp.mean().size());
  json rows = json::array();
  for (Eigen::Index r = 0; r < promp.covariance().rows(); ++r) {
    const Vec row = promp.covariance().row(r).transpose();
    rows.push_back(std::vector<double>(row.data(), row.data() + row.size()));
  }
  j["sigma_w"] = rows;
  j["sigma_y"] =
      std::vector<double>(promp.sigma_y().data(), promp.sigma_y().data() + promp.sigma_y().size());
  return j;
}

ProMP FromJson(const nlohmann::json& j, const std::string& source) {
  JsonReader in(j, source);
  const json& format = in.Require("format");
  if (!format.is_string() || format.get<std::string>() != kFormat)
    Fail({source, 0, "format"}, "expected \"{}\", got {}", kFormat, JsonReader::Describe(format));
  const long version = in.Integer(in.Require("version"), "version");
  if (version != kVersion) Fail({source, 0, "version"}, "expected {}, got {}", kVersion, version);

  // basis
  const json& bj = in.Require("basis");
  JsonReader basis_in(bj, source);
  const long n_bf = basis_in.Integer(basis_in.Require("n_bf"), "basis.n_bf");
  if (n_bf < 1 || n_bf > Basis::kMaxSize)
    Fail({source, 0, "basis.n_bf"}, "expected 1..{}, got {}", Basis::kMaxSize, n_bf);
  const double width = basis_in.Number(basis_in.Require("width"), "basis.width");
  if (!(width > 0.0 && width <= kMaxWidth))
    Fail({source, 0, "basis.width"}, "expected a width > 0 and <= {:g}, got {:g}", kMaxWidth,
         width);
  try {
    basis_in.Finish();
  } catch (const Error& e) {
    Fail({source, 0, "basis." + e.context().element}, "unknown key");
  }
  const Basis basis(static_cast<int>(n_bf), width);

  // trajectories
  const json& tj = in.Require("trajectories");
  if (!tj.is_array() || tj.empty())
    Fail({source, 0, "trajectories"}, "expected a non-empty array of names, got {}",
         JsonReader::Describe(tj));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < tj.size(); ++i) {
    if (!tj[i].is_string() || tj[i].get<std::string>().empty())
      Fail({source, 0, fmt::format("trajectories[{}]", i)}, "expected a non-empty name, got {}",
           JsonReader::Describe(tj[i]));
    const std::string name = tj[i].get<std::string>();
    if (std::find(names.begin(), names.end(), name) != names.end())
      Fail({source, 0, fmt::format("trajectories[{}]", i)}, "'{}' appears twice", name);
    names.push_back(name);
  }
  const auto dims = static_cast<Eigen::Index>(names.size());
  const Eigen::Index k = dims * n_bf;

  const double duration = in.Number("duration");
  if (!(duration > 0.0 && duration <= kMaxDuration))
    Fail({source, 0, "duration"}, "expected > 0 s and <= {:g} s, got {:g}", kMaxDuration, duration);
  const long n_demos = in.Integer(in.Require("n_demos"), "n_demos");
  if (n_demos < 0 || n_demos > kMaxDemos)
    Fail({source, 0, "n_demos"}, "expected 0..{}, got {}", kMaxDemos, n_demos);

  const Vec mu = in.Vector(in.Require("mu_w"), "mu_w", k, kMaxWeight);

  const json& sj = in.Require("sigma_w");
  if (!sj.is_array() || static_cast<Eigen::Index>(sj.size()) != k)
    Fail({source, 0, "sigma_w"}, "expected {} rows ({} trajectories x {} basis functions), got {}",
         k, dims, n_bf, sj.is_array() ? fmt::format("{}", sj.size()) : JsonReader::Describe(sj));
  Mat sigma(k, k);
  for (Eigen::Index r = 0; r < k; ++r)
    sigma.row(r) =
        in.Vector(sj[static_cast<std::size_t>(r)], fmt::format("sigma_w[{}]", r), k, kMaxVariance)
            .transpose();
  for (Eigen::Index r = 0; r < k; ++r)
    if (sigma(r, r) < 0.0)
      Fail({source, 0, fmt::format("sigma_w[{}][{}]", r, r)}, "a variance must be >= 0, got {:g}",
           sigma(r, r));
  const double scale = std::max(1.0, sigma.cwiseAbs().maxCoeff());
  for (Eigen::Index r = 0; r < k; ++r)
    for (Eigen::Index c = 0; c < r; ++c)
      if (std::abs(sigma(r, c) - sigma(c, r)) > 1e-9 * scale)
        Fail({source, 0, "sigma_w"}, "not symmetric: [{}][{}] = {} but [{}][{}] = {}", r, c,
             sigma(r, c), c, r, sigma(c, r));
  const Vec eig = Eigen::SelfAdjointEigenSolver<Mat>(sigma, Eigen::EigenvaluesOnly).eigenvalues();
  if (eig.minCoeff() < -1e-9 * std::max(1e-300, eig.cwiseAbs().maxCoeff()))
    Fail({source, 0, "sigma_w"}, "not positive semi-definite (smallest eigenvalue {})",
         eig.minCoeff());

  const Vec sigma_y = in.Vector(in.Require("sigma_y"), "sigma_y", dims, kMaxVariance);
  for (Eigen::Index d = 0; d < dims; ++d)
    if (sigma_y[d] < 0.0)
      Fail({source, 0, fmt::format("sigma_y[{}]", d)}, "expected a variance >= 0, got {}",
           sigma_y[d]);
  in.Finish();
  return ProMP(basis, names, mu, sigma, sigma_y, duration, static_cast<int>(n_demos));
}

void SaveProMP(const std::filesystem::path& file, const ProMP& promp) {
  std::ofstream out(file);
  if (!out) Fail({file.string(), 0, ""}, "cannot open file for writing");
  out << ToJson(promp).dump(2) << '\n';
  if (!out) Fail({file.string(), 0, ""}, "write failed");
}

ProMP LoadProMP(const std::filesystem::path& file) {
  return FromJson(LoadJsonFile(file), file.string());
}

std::vector<std::string> TrajectoryColumns(const Table& table) {
  std::vector<std::string> out;
  for (const auto& c : table.columns)
    if (c != "phase" && c != "time") out.push_back(c);
  return out;
}

std::vector<std::string> SharedTrajectories(const std::vector<Table>& tables) {
  if (tables.empty()) return {};
  std::vector<std::string> out;
  for (const auto& name : TrajectoryColumns(tables.front())) {
    bool everywhere = true;
    for (const auto& t : tables) everywhere = everywhere && t.HasColumn(name);
    if (everywhere) out.push_back(name);
  }
  return out;
}

Demonstration ToDemonstration(const Table& table, const std::vector<std::string>& names) {
  Demonstration demo;
  demo.id =
      table.HasMeta("id") ? table.Meta("id") : std::filesystem::path(table.source).stem().string();
  if (demo.id.empty()) demo.id = table.source;
  if (table.data.rows() < 1) Fail({table.source, 0, ""}, "demonstration has no rows");
  demo.phase = table.Column("phase");
  for (Eigen::Index t = 0; t < demo.phase.size(); ++t) {
    const double z = demo.phase[t];
    if (!(z >= 0.0 && z <= 1.0))
      Fail({table.source, 0, "phase"}, "row {}: phase {} outside [0, 1]", t + 1, z);
    if (t > 0 && z < demo.phase[t - 1])
      Fail({table.source, 0, "phase"},
           "row {}: phase {} decreases (previous {}); expected monotone", t + 1, z,
           demo.phase[t - 1]);
  }
  demo.values.resize(table.data.rows(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t d = 0; d < names.size(); ++d)
    demo.values.col(static_cast<Eigen::Index>(d)) = table.Column(names[d]);
  demo.duration = table.MetaNumber("duration");
  if (!(demo.duration > 0.0))
    Fail({table.source, 0, "duration"}, "expected a duration > 0 s, got {}", demo.duration);
  return demo;
}

DemonstrationSet LoadDemonstrations(const std::vector<std::filesystem::path>& files,
                                    const std::vector<std::string>& names) {
  if (files.empty()) Fail({"", 0, "demonstrations"}, "no demonstration files given");
  std::vector<Table> tables;
  for (const auto& f : files) tables.push_back(ReadCsv(f));
  DemonstrationSet set;
  set.names = names.empty() ? SharedTrajectories(tables) : names;
  if (set.names.empty())
    Fail({files.front().string(), 0, ""},
         "the demonstrations share no trajectory column (besides phase/time)");
  for (const auto& t : tables) set.demos.push_back(ToDemonstration(t, set.names));
  return set;
}

std::vector<ViaPoint> ParseViaPoints(const std::string& spec, const ProMP& promp) {
  const ErrorContext where{"", 0, fmt::format("via-point '{}'", spec)};
  double z = std::nan(""), var = 1e-6;
  struct Item {
    std::string name;
    double value;
    int derivative;
  };
  std::vector<Item> items;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    const std::string item = Trim(spec.substr(start, end - start));
    start = end + 1;
    if (item.empty()) Fail(where, "empty item; expected key=value pairs separated by commas");
    const auto eq = item.find('=');
    if (eq == std::string::npos) Fail(where, "item '{}': expected key=value", item);
    const std::string key = Trim(item.substr(0, eq)), text = Trim(item.substr(eq + 1));
    char* stop = nullptr;
    const double x = std::strtod(text.c_str(), &stop);
    if (text.empty() || *stop != '\0' || !std::isfinite(x))
      Fail(where, "item '{}': expected a finite number after '='", item);
    if (key == "z") {
      z = x;
    } else if (key == "var") {
      var = x;
    } else {
      const bool vel = key.size() > 4 && key.compare(key.size() - 4, 4, ".vel") == 0;
      const std::string name = vel ? key.substr(0, key.size() - 4) : key;
      if (!promp.Has(name)) {
        std::string known;
        for (const auto& n : promp.names()) known += (known.empty() ? "" : ", ") + n;
        Fail(where, "unknown trajectory '{}' (known: {}; keys z, var; suffix .vel = velocity)",
             name, known);
      }
      items.push_back({name, x, vel ? 1 : 0});
    }
    if (end == spec.size()) break;
  }
  if (std::isnan(z)) Fail(where, "missing z=<phase>");
  if (!(z >= 0.0 && z <= 1.0)) Fail(where, "z = {} outside [0, 1]", z);
  if (!(var >= 0.0)) Fail(where, "var = {}: expected a variance >= 0", var);
  if (items.empty()) Fail(where, "no trajectory given (e.g. lhand_z=0.25)");
  std::vector<ViaPoint> out;
  for (const auto& it : items)
    out.push_back({z, promp.TrajectoryIndex(it.name), it.value, var, it.derivative});
  return out;
}

}  // namespace wbmo::promp
