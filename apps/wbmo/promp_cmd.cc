// wbmo promp: fit ProMPs to demonstrations, sample them, condition them on via-points.
//   wbmo promp fit <demo.csv>... --nbf 5 [--width H] [--trajectories a,b] [--out promp.json]
//                  [--plot promp.png] [--json]
//   wbmo promp sample <promp.json> --n 10 --seed 1 --out samples.csv
//   wbmo promp condition <promp.json> --at z=0.5,lhand_z=0.25,var=1e-6 [--at ...]
//                  --out conditioned.json
//   wbmo promp show <promp.json> [--json]
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/common/error.h"
#include "wbmo/common/rng.h"
#include "wbmo/common/table.h"
#include "wbmo/promp/promp_io.h"

namespace wbmo::app {
namespace {

namespace fs = std::filesystem;
using promp::ProMP;

struct PrompOptions {
  // fit
  std::vector<std::string> demos;
  int nbf = 5;
  double width = 0.0;
  double lambda = promp::FitOptions{}.ridge_lambda;
  double prior_variance = promp::FitOptions{}.prior_variance;
  std::string trajectories;
  std::string plot;
  int points = 101;
  // sample / condition / show
  std::string input;
  int n = 10;
  std::uint64_t seed = 1;
  std::vector<std::string> at;
  // all
  std::string out;
  bool json = false;
};

std::vector<std::string> SplitNames(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    std::string item = list.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) Fail({"", 0, "--trajectories"}, "empty name in '{}'", list);
    out.push_back(item);
    start = end + 1;
  }
  return out;
}

std::vector<double> ToStd(const Vec& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json Summary(const ProMP& p) {
  nlohmann::json weights, sigma_y;
  for (int d = 0; d < p.num_trajectories(); ++d) {
    weights[p.names()[d]] = ToStd(p.weights(p.names()[d]));
    sigma_y[p.names()[d]] = p.sigma_y()[d];
  }
  return {{"trajectories", p.names()},
          {"n_demos", p.num_demos()},
          {"nbf", p.num_basis()},
          {"width", p.basis().width()},
          {"centres", ToStd(p.basis().Centres())},
          {"duration", p.duration()},
          {"mean_weights", weights},
          {"sigma_y", sigma_y}};
}

void PrintSummary(const ProMP& p) {
  std::cout << fmt::format(
      "ProMP of {} trajectories, {} demos, n_bf {}, width h {:.6g}, T {:.4g} s\n",
      p.num_trajectories(), p.num_demos(), p.num_basis(), p.basis().width(), p.duration());
  for (int d = 0; d < p.num_trajectories(); ++d) {
    const std::string& name = p.names()[d];
    const Vec w = p.weights(name);
    std::string ws;
    for (Eigen::Index i = 0; i < w.size(); ++i) ws += fmt::format("{}{:.4f}", i ? " " : "", w[i]);
    std::cout << fmt::format("  {:<10} mean weights [{}]  sigma_y {:.3g}\n", name, ws,
                             p.sigma_y()[d]);
  }
}

// CSVs for scripts/plot/promp.py: the band (mean +/- 2 sigma, Eq. 9) and the demonstrations.
void WritePlot(const ProMP& p, const promp::DemonstrationSet& set, const fs::path& png,
               int points) {
  const fs::path stem = png.parent_path() / png.stem();
  const fs::path band_csv = stem.string() + "_band.csv", demos_csv = stem.string() + "_demos.csv";
  const Vec z = Vec::LinSpaced(points, 0.0, 1.0);
  const Mat mean = p.MeanTrajectory(z), var = p.Variance(z);
  Table band;
  band.columns = {"phase"};
  for (const auto& n : p.names()) {
    band.columns.push_back(n + "_mean");
    band.columns.push_back(n + "_std");
  }
  band.data.resize(points, 1 + 2 * p.num_trajectories());
  band.data.col(0) = z;
  for (int d = 0; d < p.num_trajectories(); ++d) {
    band.data.col(1 + 2 * d) = mean.col(d);
    band.data.col(2 + 2 * d) = var.col(d).cwiseSqrt();
  }
  band.SetMeta("n_demos", fmt::format("{}", p.num_demos()));
  band.SetMeta("nbf", fmt::format("{}", p.num_basis()));
  WriteCsv(band_csv, band);

  Table demos;
  demos.columns = {"demo", "phase"};
  for (const auto& n : p.names()) demos.columns.push_back(n);
  Eigen::Index rows = 0;
  for (const auto& d : set.demos) rows += d.phase.size();
  demos.data.resize(rows, static_cast<Eigen::Index>(demos.columns.size()));
  std::string ids;
  Eigen::Index r = 0;
  for (std::size_t i = 0; i < set.demos.size(); ++i) {
    const auto& d = set.demos[i];
    ids += (i ? "," : "") + d.id;
    for (Eigen::Index t = 0; t < d.phase.size(); ++t, ++r) {
      demos.data(r, 0) = static_cast<double>(i);
      demos.data(r, 1) = d.phase[t];
      demos.data.row(r).tail(p.num_trajectories()) = d.values.row(t);
    }
  }
  demos.SetMeta("ids", ids);
  WriteCsv(demos_csv, demos);
  RunPlotScript("promp.py", {band_csv.string(), demos_csv.string(), png.string()});
}

void RunFit(const PrompOptions& o) {
  std::vector<fs::path> files(o.demos.begin(), o.demos.end());
  const std::vector<std::string> names =
      o.trajectories.empty() ? std::vector<std::string>{} : SplitNames(o.trajectories);
  const promp::DemonstrationSet set = promp::LoadDemonstrations(files, names);
  promp::FitOptions fit;
  fit.n_bf = o.nbf;
  fit.width = o.width;
  fit.ridge_lambda = o.lambda;
  fit.prior_variance = o.prior_variance;
  const ProMP p = ProMP::Fit(set.names, set.demos, fit);
  if (!o.out.empty()) promp::SaveProMP(o.out, p);
  if (!o.plot.empty()) WritePlot(p, set, o.plot, o.points);
  if (o.json) {
    nlohmann::json j = Summary(p);
    std::vector<std::string> ids;
    for (const auto& d : set.demos) ids.push_back(d.id);
    j["demos"] = ids;
    j["lambda"] = fit.ridge_lambda;
    j["prior_variance"] = fit.prior_variance;
    j["out"] = o.out;
    j["plot"] = o.plot;
    PrintJson(j);
  } else {
    PrintSummary(p);
    if (!o.out.empty()) std::cout << "wrote " << o.out << "\n";
    if (!o.plot.empty()) std::cout << "wrote " << o.plot << "\n";
  }
}

// Largest number of CSV rows (samples x phases) `promp sample` writes.
constexpr long kMaxSampleRows = 10000000;

void RunSample(const PrompOptions& o) {
  if (static_cast<long>(o.n) * o.points > kMaxSampleRows)
    Fail({"", 0, "--n"}, "--n {} x --points {} = {} rows: at most {} (the CSV is held in memory)",
         o.n, o.points, static_cast<long>(o.n) * o.points, kMaxSampleRows);
  const ProMP p = promp::LoadProMP(o.input);
  Rng rng(o.seed);
  const Mat w = p.SampleWeights(o.n, rng);
  const Vec z = Vec::LinSpaced(o.points, 0.0, 1.0);
  Table t;
  t.columns = {"sample", "phase"};
  for (const auto& n : p.names()) t.columns.push_back(n);
  t.data.resize(static_cast<Eigen::Index>(o.n) * o.points, 2 + p.num_trajectories());
  for (int s = 0; s < o.n; ++s) {
    const Mat y = p.Trajectory(z, w.row(s).transpose());
    const Eigen::Index r0 = static_cast<Eigen::Index>(s) * o.points;
    t.data.block(r0, 0, o.points, 1).setConstant(s);
    t.data.block(r0, 1, o.points, 1) = z;
    t.data.block(r0, 2, o.points, p.num_trajectories()) = y;
  }
  t.SetMeta("promp", o.input);
  t.SetMeta("seed", fmt::format("{}", o.seed));
  t.SetMeta("duration", fmt::format("{}", p.duration()));
  WriteCsv(o.out, t);
  if (o.json)
    PrintJson(
        {{"promp", o.input}, {"n", o.n}, {"seed", o.seed}, {"points", o.points}, {"out", o.out}});
  else
    std::cout << fmt::format("wrote {} samples x {} phases to {}\n", o.n, o.points, o.out);
}

// Mean and standard deviation (from Sigma_w, without sigma_y) of the quantity a via-point
// observes: y(z) or dy/dt(z) = phi'(z)^T w / T of its trajectory.
std::pair<double, double> ViaPointStats(const ProMP& p, const promp::ViaPoint& v) {
  const int n = p.num_basis();
  const Vec h = v.derivative ? Vec(p.basis().DPhi(v.z) / p.duration()) : p.basis().Phi(v.z);
  const Eigen::Index o = static_cast<Eigen::Index>(v.trajectory) * n;
  return {h.dot(p.mean().segment(o, n)), std::sqrt(h.dot(p.covariance().block(o, o, n, n) * h))};
}

void RunCondition(const PrompOptions& o) {
  const ProMP p = promp::LoadProMP(o.input);
  std::vector<promp::ViaPoint> via;
  for (const auto& spec : o.at) {
    std::vector<promp::ViaPoint> v;
    try {
      v = promp::ParseViaPoints(spec, p);
    } catch (const Error& e) {
      throw Error(std::string("--at: ") + e.what());
    }
    via.insert(via.end(), v.begin(), v.end());
  }
  const ProMP c = p.Condition(via);
  promp::SaveProMP(o.out, c);
  nlohmann::json points = nlohmann::json::array();
  for (const auto& v : via) {
    const auto [mean_before, std_before] = ViaPointStats(p, v);
    const auto [mean_after, std_after] = ViaPointStats(c, v);
    points.push_back({{"z", v.z},
                      {"trajectory", p.names()[static_cast<std::size_t>(v.trajectory)]},
                      {"kind", v.derivative ? "velocity" : "position"},
                      {"target", v.value},
                      {"variance", v.variance},
                      {"mean_before", mean_before},
                      {"mean_after", mean_after},
                      {"std_before", std_before},
                      {"std_after", std_after}});
  }
  if (o.json) {
    PrintJson({{"promp", o.input}, {"out", o.out}, {"via_points", points}});
  } else {
    for (const auto& pt : points)
      std::cout << fmt::format(
          "{} {} at z={}: {:.6g} -> {:.6g} (target {:.6g}), std (weights) {:.3g} -> {:.3g}\n",
          pt["trajectory"].get<std::string>(), pt["kind"].get<std::string>(), pt["z"].get<double>(),
          pt["mean_before"].get<double>(), pt["mean_after"].get<double>(),
          pt["target"].get<double>(), pt["std_before"].get<double>(),
          pt["std_after"].get<double>());
    std::cout << "wrote " << o.out << "\n";
  }
}

void RunShow(const PrompOptions& o) {
  const ProMP p = promp::LoadProMP(o.input);
  if (o.json)
    PrintJson(Summary(p));
  else
    PrintSummary(p);
}

void AddPrompCommand(CLI::App& root) {
  auto* cmd = root.add_subcommand("promp", "Probabilistic Movement Primitives (Eqs. 5-9)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<PrompOptions>();

  auto* fit = cmd->add_subcommand(
      "fit", "Fit one ProMP over the trajectories the demonstrations share (ridge + ML)");
  fit->add_option("demos", o->demos, "demonstration CSVs (phase + one column per trajectory)")
      ->required()
      ->check(CLI::ExistingFile);
  fit->add_option("--nbf", o->nbf, "basis functions per trajectory")
      ->check(CLI::Range(1, promp::Basis::kMaxSize))
      ->capture_default_str();
  fit->add_option("--width", o->width, "basis width h (Eq. 7); default: half-maximum overlap")
      ->check(CLI::PositiveNumber);
  fit->add_option("--lambda", o->lambda, "ridge regularization per demo")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  fit->add_option("--prior-var", o->prior_variance, "prior weight variance (covariance prior)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  fit->add_option("--trajectories", o->trajectories, "comma-separated subset (default: shared)");
  fit->add_option("--out", o->out, "write the ProMP as JSON");
  fit->add_option("--plot", o->plot, "write a Fig. 3-style PNG (and its CSVs beside it)");
  fit->add_option("--points", o->points, "phases in the plot")->check(CLI::Range(2, 100000));
  fit->add_flag("--json", o->json, "print one JSON object");
  fit->callback([o] { RunFit(*o); });

  auto* sample = cmd->add_subcommand("sample", "Draw seeded trajectories from a ProMP");
  sample->add_option("promp", o->input, "ProMP JSON")->required()->check(CLI::ExistingFile);
  sample->add_option("--n", o->n, "number of samples")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sample->add_option("--seed", o->seed, "random seed")->capture_default_str();
  sample->add_option("--points", o->points, "phases per sample")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  sample->add_option("--out", o->out, "CSV: sample, phase, one column per trajectory")->required();
  sample->add_flag("--json", o->json, "print one JSON object");
  sample->callback([o] { RunSample(*o); });

  auto* cond = cmd->add_subcommand("condition", "Condition a ProMP on via-points");
  cond->add_option("promp", o->input, "ProMP JSON")->required()->check(CLI::ExistingFile);
  cond->add_option("--at", o->at,
                   "via-point z=<phase>,<trajectory>[.vel]=<value>[,...][,var=<variance>]")
      ->required();
  cond->add_option("--out", o->out, "conditioned ProMP JSON")->required();
  cond->add_flag("--json", o->json, "print one JSON object");
  cond->callback([o] { RunCondition(*o); });

  auto* show = cmd->add_subcommand("show", "Summarize a ProMP file");
  show->add_option("promp", o->input, "ProMP JSON")->required()->check(CLI::ExistingFile);
  show->add_flag("--json", o->json, "print one JSON object");
  show->callback([o] { RunShow(*o); });
}

}  // namespace

WBMO_REGISTER_COMMAND(promp, AddPrompCommand);

}  // namespace wbmo::app
