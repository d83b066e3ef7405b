// `wbmo export` as a user runs it, on one real roll-out of r_all shared by the checks: the files
// against `wbmo rollout --log` of the same set, the YAML against the CSV, times, joint ranges,
// the keyframes as MuJoCo reads them; --from DIR --best on a campaign folder; the errors (one
// line on stderr, exit status 1).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "wbmo/common/table.h"
#include "wbmo/robot/mjcf.h"
#include "wbmo/robot/robot_model.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using wbmo::Table;
using wbmo::Vec;
using wbmo::test::CliRun;
using json = nlohmann::json;

const std::string kConfig = wbmo::test::Src("configs/lift_box.yaml");

CliRun Export(const std::string& args) {
  return wbmo::test::RunWbmo("export --config " + kConfig + " " + args);
}

std::string Q(const fs::path& p) { return wbmo::test::Quote(p.string()); }

// One wbmo::Error line on stderr and exit status 1.
void ExpectOneError(const CliRun& r, const std::string& part) {
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.err, StartsWith("wbmo: error: "));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(part));
}

void WriteText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A results.json of `records` (campaign folder without units/).
fs::path Campaign(const fs::path& dir, const json& records) {
  WriteText(dir / "results.json", json{{"campaign", json::object()}, {"units", records}}.dump(2));
  return dir;
}

json Record(const std::string& set, const std::string& id, bool feasible, json f_star,
            const json& weights) {
  return {{"set", set},
          {"id", id},
          {"algorithm", "test"},
          {"seed", 1},
          {"feasible_end", feasible},
          {"F_star", f_star},
          {"best_weights", weights}};
}

// `wbmo rollout --set r_all --json --log` and `wbmo export --set r_all` once for every test.
class ExportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(wbmo::test::ScratchDir("export_cli"));
    const CliRun rollout = wbmo::test::RunWbmo("rollout --config " + kConfig +
                                               " --set r_all --json --log " + Q(*dir_ / "log.csv"));
    ASSERT_EQ(rollout.exit_code, 0) << rollout.err;
    rollout_ = new json(json::parse(rollout.out));
    log_ = new Table(wbmo::ReadCsv(*dir_ / "log.csv"));
    run_ = new CliRun(Export("--set r_all --out " + Q(*dir_ / "r_all")));
    ASSERT_EQ(run_->exit_code, 0) << run_->err;
    csv_ = new Table(wbmo::ReadCsv(*dir_ / "r_all" / "trajectory.csv"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete csv_;
    delete run_;
    delete log_;
    delete rollout_;
    delete dir_;
  }
  static Vec Col(const std::string& name) { return csv_->Column(name); }
  static std::vector<std::string> Joints() {
    std::vector<std::string> out;
    for (const auto& c : csv_->columns)
      if (c.rfind("q:", 0) == 0) out.push_back(c.substr(2));
    return out;
  }
  // The row of the roll-out's log at time t.
  static Eigen::Index LogRow(double t) {
    const Vec lt = log_->Column("t");
    for (Eigen::Index i = 0; i < lt.size(); ++i)
      if (lt[i] == t) return i;
    ADD_FAILURE() << "no log row at t = " << t;
    return 0;
  }

  static fs::path* dir_;
  static json* rollout_;
  static Table* log_;
  static CliRun* run_;
  static Table* csv_;
};
fs::path* ExportCli::dir_ = nullptr;
json* ExportCli::rollout_ = nullptr;
Table* ExportCli::log_ = nullptr;
CliRun* ExportCli::run_ = nullptr;
Table* ExportCli::csv_ = nullptr;

TEST_F(ExportCli, PrintsTheVerdictTheSamplesAndTheFiles) {
  const std::string& out = run_->out;
  EXPECT_THAT(out, HasSubstr(fmt::format("set r_all: FEASIBLE, F = {:.4f}",
                                         (*rollout_)["cost"].get<double>())));
  EXPECT_THAT(out, HasSubstr("weights: the set's ProMP mean weights"));
  EXPECT_THAT(out, HasSubstr("251 samples at 50 Hz (1 in 4 of the 1000 control ticks, and the "
                             "last), t = 0 .. 4.995 s, 28 joints"));
  EXPECT_THAT(out, HasSubstr("trajectory.csv"));
  EXPECT_THAT(out, HasSubstr("trajectory.yaml"));
  EXPECT_THAT(out, HasSubstr("icub.xml with 251 keys (reloaded and checked)"));
  EXPECT_THAT(out, HasSubstr("mujoco-simulate "));
  EXPECT_EQ(csv_->Meta("set"), "r_all");
  EXPECT_EQ(csv_->Meta("feasible"), "true");
  EXPECT_EQ(csv_->MetaNumber("cost_F"), (*rollout_)["cost"].get<double>());
}

TEST_F(ExportCli, TheCsvIsTheRolloutsLogAtTheSamples) {
  ASSERT_EQ(csv_->data.rows(), 251);
  const double max_clamp =
      csv_->HasMeta("largest_clamp_rad") ? csv_->MetaNumber("largest_clamp_rad") : 0.0;
  int clamped = 0;
  const Vec t = Col("t");
  for (Eigen::Index s = 0; s < t.size(); ++s) {
    const Eigen::Index k = LogRow(t[s]);
    for (int i = 0; i < 7; ++i) {
      const char* base[] = {"base_x",  "base_y",  "base_z", "base_qw",
                            "base_qx", "base_qy", "base_qz"};
      EXPECT_EQ(Col(base[i])[s], log_->Column("base_" + std::to_string(i))[k]);
    }
    for (const std::string& j : Joints()) {
      EXPECT_EQ(Col("tau:" + j)[s], log_->Column("tau:" + j)[k]) << j;
      EXPECT_EQ(Col("tau_limit:" + j)[s], log_->Column("tau_limit:" + j)[k]) << j;
      const double q = Col("q:" + j)[s], measured = log_->Column("q:" + j)[k];
      if (q != measured) ++clamped;
      EXPECT_LE(std::abs(q - measured), max_clamp * (1 + 1e-6)) << j;
    }
  }
  EXPECT_EQ(std::to_string(clamped), csv_->Meta("clamped_positions"));
}

TEST_F(ExportCli, TimesIncreaseStrictly) {
  const Vec t = Col("t");
  EXPECT_EQ(t[0], 0.0);
  for (Eigen::Index i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]) << i;
  EXPECT_NEAR(t[t.size() - 1], 4.995, 1e-12);
}

TEST_F(ExportCli, TheYamlRoundTripsTheCsv) {
  const YAML::Node y = YAML::LoadFile((*dir_ / "r_all" / "trajectory.yaml").string());
  const auto names = y["joint_names"].as<std::vector<std::string>>();
  EXPECT_EQ(names, Joints());
  const YAML::Node points = y["points"];
  const YAML::Node poses = y["base_pose"]["poses"];
  ASSERT_EQ(static_cast<Eigen::Index>(points.size()), csv_->data.rows());
  ASSERT_EQ(poses.size(), points.size());
  EXPECT_EQ(y["wbmo"]["set"].as<std::string>(), "r_all");
  double worst = 0.0;
  for (std::size_t s = 0; s < points.size(); ++s) {
    const auto r = static_cast<Eigen::Index>(s);
    const YAML::Node p = points[s];
    const double t = p["time_from_start"]["sec"].as<double>() +
                     1e-9 * p["time_from_start"]["nanosec"].as<double>();
    EXPECT_NEAR(t, Col("t")[r], 1e-9);
    const auto pos = p["positions"].as<std::vector<double>>();
    const auto vel = p["velocities"].as<std::vector<double>>();
    const auto eff = p["effort"].as<std::vector<double>>();
    ASSERT_EQ(pos.size(), names.size());
    for (std::size_t j = 0; j < names.size(); ++j) {
      worst = std::max(worst, std::abs(pos[j] - Col("q:" + names[j])[r]));
      worst = std::max(worst, std::abs(vel[j] - Col("dq:" + names[j])[r]));
      worst = std::max(worst, std::abs(eff[j] - Col("tau:" + names[j])[r]));
    }
    const YAML::Node pose = poses[s];
    worst = std::max(worst, std::abs(pose["position"]["z"].as<double>() - Col("base_z")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["w"].as<double>() - Col("base_qw")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["y"].as<double>() - Col("base_qy")[r]));
  }
  EXPECT_LE(worst, 1e-12);
}

// Against the model the roll-out ran on; keyframes.xml's ranges are MuJoCo's 6-digit copies.
TEST_F(ExportCli, EveryPositionLiesWithinItsJointRange) {
  const auto model = wbmo::robot::RobotModel::Load(std::string(WBMO_SOURCE_DIR) + "/models/icub");
  const mjModel* m = model.mj();
  const wbmo::robot::MjModelPtr file = wbmo::robot::LoadMjcfFile(*dir_ / "r_all" / "keyframes.xml");
  ASSERT_EQ(file->njnt, m->njnt);
  int checked = 0;
  for (int j = 0; j < m->njnt; ++j) {
    if (!m->jnt_limited[j]) continue;
    const std::string name = mj_id2name(m, mjOBJ_JOINT, j);
    const Vec q = Col("q:" + name);
    EXPECT_GE(q.minCoeff(), m->jnt_range[2 * j]) << name;
    EXPECT_LE(q.maxCoeff(), m->jnt_range[2 * j + 1]) << name;
    for (int i = 0; i < 2; ++i) {  // 6 significant digits
      const double x = m->jnt_range[2 * j + i];
      EXPECT_LE(std::abs(file->jnt_range[2 * j + i] - x), 5e-6 * std::abs(x) + 1e-12) << name;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 28);
}

TEST_F(ExportCli, TheKeyframesLoadWithTheCsvsPositionsBasePoseAndTheBox) {
  const wbmo::robot::MjModelPtr m = wbmo::robot::LoadMjcfFile(*dir_ / "r_all" / "keyframes.xml");
  ASSERT_EQ(m->nkey, csv_->data.rows());
  ASSERT_EQ(m->nmocap, 1);
  const char* base[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  double worst = 0.0, box_rise = 0.0;
  for (int k = 0; k < m->nkey; ++k) {
    EXPECT_EQ(m->key_time[k], Col("t")[k]);
    const double* qpos = m->key_qpos + k * m->nq;
    for (int i = 0; i < 7; ++i) worst = std::max(worst, std::abs(qpos[i] - Col(base[i])[k]));
    for (const std::string& j : Joints()) {
      const int id = mj_name2id(m.get(), mjOBJ_JOINT, j.c_str());
      ASSERT_GE(id, 0) << j;
      worst = std::max(worst, std::abs(qpos[m->jnt_qposadr[id]] - Col("q:" + j)[k]));
    }
    // The box where the roll-out had it.
    const Eigen::Index r = LogRow(Col("t")[k]);
    EXPECT_EQ(m->key_mpos[3 * k + 0], log_->Column("box_x")[r]);
    EXPECT_EQ(m->key_mpos[3 * k + 2], log_->Column("box_z")[r]);
    box_rise = std::max(box_rise, m->key_mpos[3 * k + 2] - m->key_mpos[2]);
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(box_rise, 0.1);  // lifted
}

TEST_F(ExportCli, FromACampaignTheBestFeasibleRunOfTheSet) {
  const json start = (*rollout_)["weights"];
  json other = start;
  other["waist_z[2]"] = other["waist_z[2]"].get<double>() + 0.05;
  const fs::path dir = wbmo::test::ScratchDir("export_from");
  Campaign(dir, json::array({Record("r_all", "r_all/ags/seed-1", false, nullptr, other),
                             Record("r_all", "r_all/ccmaes/seed-3", true, 200.0, other),
                             Record("r_all", "r_all/cobyla/seed-1", true, 100.0, start),
                             Record("s1", "s1/cobyla/seed-1", true, 1.0, other)}));
  const CliRun r = Export("--set r_all --from " + Q(dir) + " --best --out " + Q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("best feasible of 3 runs of r_all, 2 feasible: "
                               "r_all/cobyla/seed-1, F* = 100"));
  // The recorded F* is made up: the re-run says so.
  EXPECT_THAT(r.err, HasSubstr("the roll-out of r_all/cobyla/seed-1 gives F = "));
  // Those are the set's own weights: the motion of the shared export.
  const Table best = wbmo::ReadCsv(dir / "out" / "trajectory.csv");
  EXPECT_EQ(best.columns, csv_->columns);
  EXPECT_TRUE(best.data == csv_->data);
  fs::remove_all(dir);
}

TEST(ExportCliErrors, OneLineNamingTheFileOrKey) {
  const fs::path dir = wbmo::test::ScratchDir("export_errors");
  ExpectOneError(Export("--set nope --out " + Q(dir / "o")),
                 "lift_box.yaml: --set: unknown initial set 'nope' (sets: r1,");
  ExpectOneError(
      Export("--set r_all --weights w.json --from " + Q(dir) + " --best --out " + Q(dir / "o")),
      "--weights and --from are exclusive");
  ExpectOneError(Export("--set r_all --from " + Q(dir) + " --out " + Q(dir / "o")),
                 "--from needs --best");
  EXPECT_FALSE(fs::exists(dir / "o"));

  // A campaign where no run of r_all is feasible, and one without r_all.
  const json w = {{"x", json::array({0, 0, 0, 0, 0, 0, 0, 0, 0, 0})}};
  const fs::path none = Campaign(
      dir / "none", json::array({Record("r_all", "r_all/ags/seed-1", false, nullptr, w),
                                 Record("r_all", "r_all/cobyla/seed-1", false, nullptr, w)}));
  ExpectOneError(Export("--set r_all --from " + Q(none) + " --best --out " + Q(dir / "o")),
                 (none / "results.json").string() +
                     ": no feasible run of set r_all: all 2 runs ended infeasible");
  const fs::path absent =
      Campaign(dir / "absent", json::array({Record("s1", "s1/cobyla/seed-1", true, 9.0, w)}));
  ExpectOneError(
      Export("--set r_all --from " + Q(absent) + " --best --out " + Q(dir / "o")),
      (absent / "results.json").string() + ": no finished run of set r_all (sets with runs: s1)");

  // A weights file of the wrong size, an output folder that cannot be made.
  WriteText(dir / "bad.json", "[0.5, 0.5]");
  ExpectOneError(Export("--set r_all --weights " + Q(dir / "bad.json") + " --out " + Q(dir / "o")),
                 (dir / "bad.json").string());
  WriteText(dir / "file", "x");
  ExpectOneError(Export("--set r_all --out " + Q(dir / "file" / "sub")),
                 (dir / "file" / "sub").string() + ": cannot create the output folder");
  EXPECT_FALSE(fs::exists(dir / "o"));
  ExpectOneError(Export("--set r_all --rate 0 --out " + Q(dir / "o")), "--rate");
  fs::remove_all(dir);
}

}  // namespace
