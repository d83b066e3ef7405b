#include "wbmo/bench/lift_box_problem.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "wbmo/bench/campaign.h"
#include "wbmo/bench/config.h"
#include "wbmo/bench/store.h"
#include "wbmo/common/error.h"
#include "wbmo/common/json.h"
#include "wbmo/common/table.h"
#include "wbmo/common/yaml.h"
#include "wbmo/sim/render.h"
#include "wbmo/task/lift_box/initial_sets.h"

namespace wbmo::bench {
namespace fs = std::filesystem;
using nlohmann::json;

// ---- Problem --------------------------------------------------------------------------------

LiftBoxProblem::LiftBoxProblem(std::shared_ptr<const task::LiftBoxTask> task, std::string set)
    : task_(std::move(task)), set_(std::move(set)), worker_(task_) {
  (void)task_->Set(set_);  // throws for an unknown set
}

optim::Evaluation LiftBoxProblem::Evaluate(const Vec& x) {
  return Evaluate(x, task::EarlyStop::kOff);
}

optim::Evaluation LiftBoxProblem::EvaluateVerdict(const Vec& x) {
  return Evaluate(x, task::EarlyStop::kWhenInfeasible);
}

optim::Evaluation LiftBoxProblem::Evaluate(const Vec& x, task::EarlyStop early_stop) {
  last_ = worker_.Evaluate(set_, x, early_stop);
  optim::Evaluation e;
  e.f = last_.cost;
  e.g = last_.margins;
  return e;
}

Vec LiftBoxStartPoint(const task::LiftBoxTask& task, const std::string& set, bool* clipped) {
  const Vec x = task.StartPoint(set);
  const Vec c = x.cwiseMax(task.lower()).cwiseMin(task.upper());
  if (clipped != nullptr) *clipped = (c.array() != x.array()).any();
  return c;
}

// ---- Source ---------------------------------------------------------------------------------

LiftBoxSource::LiftBoxSource(std::shared_ptr<const task::LiftBoxTask> task)
    : task_(std::move(task)) {
  for (const auto& set : task_->SetNames()) {
    bool clipped = false;
    const Vec x0 = LiftBoxStartPoint(*task_, set, &clipped);
    if (clipped) {
      const Vec raw = task_->StartPoint(set);
      std::string what;
      for (Eigen::Index i = 0; i < raw.size(); ++i)
        if (raw[i] != x0[i])
          what += fmt::format(" {}={:.4f}->{:.4f}",
                              task_->variable_names()[static_cast<std::size_t>(i)], raw[i], x0[i]);
      std::fprintf(stderr, "benchmark: set %s starts outside the bounds of Eq. 14; clipped:%s\n",
                   set.c_str(), what.c_str());
    }
  }
}

Vec LiftBoxSource::StartPoint(const std::string& set) const {
  return LiftBoxStartPoint(*task_, set);
}

std::unique_ptr<optim::Problem> LiftBoxSource::MakeProblem(const std::string& set) const {
  return std::make_unique<LiftBoxProblem>(task_, set);
}

namespace {

std::string FileDigest(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "missing";
  std::stringstream ss;
  ss << in.rdbuf();
  return Fnv1a64Hex(ss.str());
}

}  // namespace

std::string LiftBoxSource::Fingerprint() const {
  const task::LiftBoxConfig& c = task_->config();
  std::ostringstream out;
  // The experiment as read (comments and layout do not count), without the campaign section.
  out << "lift_box config\n" << c.experiment << "\n";
  if (!c.overrides.empty()) out << "overrides\n" << c.overrides << "\n";
  // Robot model files.
  const fs::path robot_dir = fs::is_directory(c.robot) ? c.robot : c.robot.parent_path();
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(robot_dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    out << "robot " << fs::relative(f, robot_dir).string() << " " << FileDigest(f) << "\n";
  // The manifest and every recording it names.
  out << "manifest " << FileDigest(c.manifest) << "\n";
  for (const auto& f : task_->demonstration_files())
    out << "demo " << fs::relative(f, c.manifest.parent_path()).string() << " " << FileDigest(f)
        << "\n";
  return out.str();
}

json LiftBoxSource::Versions() const { return {{"mujoco", mj_versionString()}}; }

std::unique_ptr<ProblemSource> LoadLiftBoxSource(const fs::path& config, CampaignSpec* spec) {
  bool has_campaign = false;
  auto task = task::LiftBoxTask::Load(task::LoadLiftBoxConfig(config, [&](const YamlMap& section) {
    has_campaign = true;
    if (spec != nullptr) *spec = ParseCampaignSpec(section);
  }));
  if (spec != nullptr && !has_campaign)
    Fail({config.string(), 0, "optimization"},
         "the config has no campaign section (optimization: algorithms with budgets)");
  return std::make_unique<LiftBoxSource>(std::move(task));
}

// ---- Artifacts (Figs. 8-9, videos) -----------------------------------------------------------

namespace {

std::string Cell(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : "nan"; }

}  // namespace

void LiftBoxSource::WriteArtifacts(const json& units, const CampaignSpec& spec, const fs::path& out,
                                   bool videos) const {
  const std::vector<std::string> sets = SetNames();
  const std::string set = TrajectorySet(spec, sets);
  const task::InitialSet& s = task_->Set(set);
  const auto& variables = task_->variable_names();
  const Vec x0 = StartPoint(set);

  // Finished units of that set with a feasible F*, in results order.
  struct Optimized {
    std::string id, algorithm;
    std::uint64_t seed;
    double f_star;
    Vec x;
  };
  std::vector<Optimized> optimized;
  for (const auto& u : units) {
    if (u.value("set", std::string()) != set || !u.value("feasible_end", false)) continue;
    if (!u.contains("F_star") || !u["F_star"].is_number()) continue;
    const std::string id = u["id"].get<std::string>();
    Vec x;
    try {
      x = ReadNamedValues(u["best_weights"], variables, id + " best_weights");
    } catch (const Error& e) {
      std::fprintf(stderr, "benchmark: warning: unit %s left out of the figures: %s\n", id.c_str(),
                   e.what());
      continue;
    }
    optimized.push_back({id, u["algorithm"].get<std::string>(), u["seed"].get<std::uint64_t>(),
                         u["F_star"].get<double>(), x});
  }

  // Fig. 8: optimized reference trajectories (ProMP mean y(z) for the weights), z in [0, 1].
  constexpr int kPoints = 201;
  const Vec z = Vec::LinSpaced(kPoints, 0.0, 1.0);
  std::vector<int> traj;
  std::vector<std::string> traj_names;
  for (const auto& var : task_->config().variables) {
    traj.push_back(s.promp.TrajectoryIndex(var.trajectory));
    traj_names.push_back(var.trajectory);
  }
  Table t;
  std::vector<Mat> blocks;
  t.columns.push_back("t");
  const auto add = [&](const std::string& prefix, const Vec& x) {
    const Mat y = s.promp.Trajectory(z, task_->FullWeights(s, x));
    Mat b(kPoints, static_cast<Eigen::Index>(traj.size()));
    for (std::size_t k = 0; k < traj.size(); ++k) {
      b.col(static_cast<Eigen::Index>(k)) = y.col(traj[k]);
      t.columns.push_back(prefix + ":" + traj_names[k]);
    }
    blocks.push_back(b);
  };
  add("initial", x0);
  for (const auto& o : optimized) {
    if (o.x.allFinite()) add(fmt::format("{}:{}", o.algorithm, o.seed), o.x);
  }
  t.data.resize(kPoints, static_cast<Eigen::Index>(t.columns.size()));
  t.data.col(0) = z * s.promp.duration();
  Eigen::Index col = 1;
  for (const auto& b : blocks) {
    t.data.middleCols(col, b.cols()) = b;
    col += b.cols();
  }
  t.SetMeta("set", set);
  t.SetMeta("what", "reference trajectories y(t) = ProMP mean with the given weights (Eq. 9)");
  WriteCsv(out / "trajectories.csv", t);

  if (optimized.empty()) {
    std::fprintf(stderr,
                 "benchmark: no feasible optimized unit of set %s yet: no torques.csv, no "
                 "videos\n",
                 set.c_str());
    return;
  }
  const auto best =
      std::min_element(optimized.begin(), optimized.end(),
                       [](const auto& a, const auto& b) { return a.f_star < b.f_star; });

  // Fig. 9: re-run the initial and the best roll-out with their logs.
  LiftBoxProblem problem(task_, set);
  problem.Evaluate(x0);
  const task::Evaluation e0 = problem.last();
  const task::LiftBoxLog run0 = problem.log();
  const sim::RolloutLog& log0 = run0.rollout;
  problem.Evaluate(best->x);
  const task::Evaluation e1 = problem.last();
  const task::LiftBoxLog run1 = problem.log();
  const sim::RolloutLog& log1 = run1.rollout;
  if (e1.cost != best->f_star)
    std::fprintf(stderr,
                 "benchmark: warning: re-running %s gives F = %.17g, the campaign recorded %.17g "
                 "(the roll-out is not deterministic)\n",
                 best->id.c_str(), e1.cost, best->f_star);

  const auto& model = task_->model();
  std::ostringstream csv;
  csv << "# set: " << set << "\n# optimized: " << best->id << "\nt";
  struct Column {
    const sim::RolloutLog* log;
    int joint;
  };
  std::vector<Column> columns;
  for (const auto* run : {"initial", "optimized"}) {
    for (const char* group : {"hips", "torso", "shoulders"}) {
      for (int j : model.GroupJoints(group)) {
        csv << "," << run << ":" << group << ":"
            << model.joints()[static_cast<std::size_t>(j)].name;
        columns.push_back({std::string(run) == "initial" ? &log0 : &log1, j});
      }
    }
  }
  csv << "\n";
  const int rows = std::max(log0.steps, log1.steps);
  const double dt = log0.control_period > 0 ? log0.control_period : log1.control_period;
  for (int k = 0; k < rows; ++k) {
    csv << Cell(k * dt);
    for (const auto& c : columns)
      csv << "," << (k < c.log->steps ? Cell(c.log->tau(k, c.joint)) : std::string("nan"));
    csv << "\n";
  }
  WriteFileAtomically(out / "torques.csv", csv.str());

  json rollouts = {{"set", set},
                   {"initial", task::EvaluationJson(e0, variables, x0)},
                   {"best", task::EvaluationJson(e1, variables, best->x)}};
  rollouts["best"]["unit"] = best->id;
  rollouts["best"]["recorded_F_star"] = best->f_star;

  if (videos) {
    json v = json::object();
    for (const auto& [name, log] :
         {std::pair<std::string, const task::LiftBoxLog*>{"initial", &run0}, {"best", &run1}}) {
      const fs::path file = out / "videos" / fmt::format("{}_{}.mp4", set, name);
      try {
        fs::create_directories(file.parent_path());
        const sim::VideoResult r = sim::WriteRolloutVideo(
            model, log->rollout, file, task::VideoSceneOf(*log, model, task_->config().scene));
        v[name] = {{"file", fs::relative(file, out).string()},
                   {"frames", r.frames},
                   {"backend", r.backend}};
      } catch (const std::exception& e) {
        std::fprintf(stderr, "benchmark: warning: no video %s: %s\n", file.c_str(), e.what());
        v[name] = {{"error", e.what()}};
      }
    }
    rollouts["videos"] = v;
  }
  WriteFileAtomically(out / "rollouts.json", rollouts.dump(2) + "\n");
}

}  // namespace wbmo::bench
