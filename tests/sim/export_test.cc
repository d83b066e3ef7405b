// sim/export.h on a synthetic roll-out log of the iCub model (every value known): the samples
// kept, the CSV against the log, the YAML against the CSV, the joint ranges, the keyframes as
// MuJoCo reads them back, the model's own keys replaced, and the errors.
#include "wbmo/sim/export.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "error_of.h"
#include "wbmo/common/rng.h"
#include "wbmo/robot/mjcf.h"

namespace wbmo::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSource(WBMO_SOURCE_DIR);

const robot::RobotModel& Model() {
  static const robot::RobotModel model = robot::RobotModel::Load(kSource / "models/icub");
  return model;
}

fs::path Scratch(const std::string& tag) {
  static int n = 0;
  const fs::path p =
      fs::temp_directory_path() /
      ("wbmo_export_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(++n));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

constexpr int kSteps = 23;
constexpr double kPeriod = 0.005;
// The one joint angle put beyond its range, and by how much.
constexpr int kOverTick = 8;
constexpr double kOver = 0.004;

// A log of `steps` ticks: joints uniform in their ranges, a unit base quaternion, random
// velocities, torques and targets; one angle beyond its upper limit at kOverTick.
RolloutLog SyntheticLog(const robot::RobotModel& model, int steps) {
  RolloutLog log;
  log.control_period = kPeriod;
  log.physics_dt = model.timestep();
  log.planned_steps = steps;
  log.task_steps = steps;
  log.nq = model.nq();
  log.nv = model.nv();
  for (const auto& j : model.joints()) log.joint_names.push_back(j.name);
  log.Allocate(static_cast<int>(model.joints().size()));
  log.steps = steps;
  Rng rng(7);
  for (int k = 0; k < steps; ++k) {
    log.time[k] = k * kPeriod;
    Vec q = model.home_qpos();
    q[0] += rng.Uniform(-0.1, 0.1);
    q[2] += rng.Uniform(-0.1, 0.1);
    Eigen::Vector4d quat(1.0, rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), 0.1);
    q.segment<4>(3) = quat.normalized();
    for (std::size_t i = 0; i < model.joints().size(); ++i) {
      const robot::Joint& j = model.joints()[i];
      q[j.qpos_adr] = rng.Uniform(j.lower, j.upper);
      log.q_joint(k, static_cast<Eigen::Index>(i)) = q[j.qpos_adr];
      log.q_target(k, static_cast<Eigen::Index>(i)) = rng.Uniform(j.lower, j.upper);
      log.tau(k, static_cast<Eigen::Index>(i)) = rng.Uniform(-30, 30);
      log.tau_limit(k, static_cast<Eigen::Index>(i)) = rng.Uniform(-5, 5);
    }
    if (k == kOverTick) q[model.joints()[3].qpos_adr] = model.joints()[3].upper + kOver;
    log.qpos.row(k) = q.transpose();
    for (int i = 0; i < model.nv(); ++i) log.qvel(k, i) = rng.Uniform(-1, 1);
  }
  return log;
}

// The box's path: a line (3 columns per tick).
MatRM BoxPath(int steps) {
  MatRM p(steps, 3);
  for (int k = 0; k < steps; ++k) p.row(k) << 0.2 + 0.001 * k, 0.0, 0.075 + 0.01 * k;
  return p;
}

// One export of the synthetic log at 50 Hz (stride 4 at 200 Hz), shared by the tests.
class ExportFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    log_ = new RolloutLog(SyntheticLog(Model(), kSteps));
    box_ = new MatRM(BoxPath(kSteps));
    dir_ = new fs::path(Scratch("files"));
    ExportOptions o;
    o.rate = 50.0;
    o.mocap.push_back({0, box_});
    o.meta = {{"set", "synthetic"}};
    result_ = new ExportResult(ExportMotion(Model(), *log_, *dir_ / "out", o));
    csv_ = new Table(ReadCsv(result_->csv));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete csv_;
    delete result_;
    delete dir_;
    delete box_;
    delete log_;
  }
  static Vec Col(const std::string& name) { return csv_->Column(name); }

  static RolloutLog* log_;
  static MatRM* box_;
  static fs::path* dir_;
  static ExportResult* result_;
  static Table* csv_;
};
RolloutLog* ExportFiles::log_ = nullptr;
MatRM* ExportFiles::box_ = nullptr;
fs::path* ExportFiles::dir_ = nullptr;
ExportResult* ExportFiles::result_ = nullptr;
Table* ExportFiles::csv_ = nullptr;

TEST(ExportTicks, EveryStrideTicksAndTheLast) {
  const RolloutLog log = SyntheticLog(Model(), kSteps);
  EXPECT_EQ(ExportTicks(log, 50.0), (std::vector<int>{0, 4, 8, 12, 16, 20, 22}));
  EXPECT_EQ(ExportTicks(log, 40.0), (std::vector<int>{0, 5, 10, 15, 20, 22}));
  std::vector<int> all(kSteps);
  for (int k = 0; k < kSteps; ++k) all[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(ExportTicks(log, 200.0), all);
  EXPECT_EQ(ExportTicks(log, 1e6), all);
  EXPECT_EQ(ExportTicks(log, 0.01), (std::vector<int>{0, 22}));
  EXPECT_THAT(ErrorOf([&] { ExportTicks(log, 0.0); }), HasSubstr("rate"));
  EXPECT_THAT(ErrorOf([&] { ExportTicks(log, NAN); }), HasSubstr("rate"));
  RolloutLog empty = log;
  empty.steps = 0;
  EXPECT_THAT(ErrorOf([&] { ExportTicks(empty, 50.0); }), HasSubstr("no control tick"));
}

TEST(ExportTicks, SecNanosecRoundsToTheNanosecond) {
  EXPECT_EQ(SecNanosec(0.0), std::make_pair(0LL, 0LL));
  EXPECT_EQ(SecNanosec(4.995), std::make_pair(4LL, 995000000LL));
  EXPECT_EQ(SecNanosec(1.9999999999), std::make_pair(2LL, 0LL));
  EXPECT_EQ(SecNanosec(12.5), std::make_pair(12LL, 500000000LL));
}

TEST_F(ExportFiles, CsvHoldsTheLogAtTheSampledTicks) {
  const std::vector<int> ticks{0, 4, 8, 12, 16, 20, 22};
  ASSERT_EQ(result_->motion.ticks, ticks);
  ASSERT_EQ(csv_->data.rows(), 7);
  EXPECT_EQ(csv_->Meta("set"), "synthetic");
  EXPECT_EQ(csv_->Meta("samples"), "7");
  EXPECT_EQ(csv_->Meta("rate_hz"), "50");
  const char* base[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  for (std::size_t s = 0; s < ticks.size(); ++s) {
    const int k = ticks[s];
    const auto r = static_cast<Eigen::Index>(s);
    EXPECT_EQ(Col("t")[r], log_->time[k]);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(Col(base[i])[r], log_->qpos(k, i)) << base[i];
    for (std::size_t i = 0; i < Model().joints().size(); ++i) {
      const robot::Joint& j = Model().joints()[i];
      const auto c = static_cast<Eigen::Index>(i);
      if (!(k == kOverTick && i == 3)) {
        EXPECT_EQ(Col("q:" + j.name)[r], log_->qpos(k, j.qpos_adr));
      }
      EXPECT_EQ(Col("dq:" + j.name)[r], log_->qvel(k, j.dof_adr));
      EXPECT_EQ(Col("tau:" + j.name)[r], log_->tau(k, c));
      EXPECT_EQ(Col("tau_limit:" + j.name)[r], log_->tau_limit(k, c));
    }
  }
}

TEST_F(ExportFiles, TimesIncreaseStrictly) {
  const Vec t = Col("t");
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[t.size() - 1], log_->time[kSteps - 1]);
  for (Eigen::Index i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]) << i;
  const YAML::Node y = YAML::LoadFile(result_->yaml.string());
  long long previous = -1;
  for (const auto& p : y["points"]) {
    const long long ns = p["time_from_start"]["sec"].as<long long>() * 1000000000LL +
                         p["time_from_start"]["nanosec"].as<long long>();
    EXPECT_GT(ns, previous);
    previous = ns;
  }
}

TEST_F(ExportFiles, YamlRoundTripsTheCsv) {
  const YAML::Node y = YAML::LoadFile(result_->yaml.string());
  EXPECT_EQ(y["header"]["frame_id"].as<std::string>(), "world");
  const auto names = y["joint_names"].as<std::vector<std::string>>();
  ASSERT_EQ(names.size(), Model().joints().size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], Model().joints()[i].name);
  const YAML::Node points = y["points"];
  const YAML::Node poses = y["base_pose"]["poses"];
  ASSERT_EQ(static_cast<Eigen::Index>(points.size()), csv_->data.rows());
  ASSERT_EQ(poses.size(), points.size());
  EXPECT_EQ(y["base_pose"]["child_frame_id"].as<std::string>(), "root_link");
  EXPECT_EQ(y["wbmo"]["set"].as<std::string>(), "synthetic");
  double worst = 0.0;
  for (std::size_t s = 0; s < points.size(); ++s) {
    const auto r = static_cast<Eigen::Index>(s);
    const YAML::Node p = points[s];
    const double t = p["time_from_start"]["sec"].as<double>() +
                     1e-9 * p["time_from_start"]["nanosec"].as<double>();
    EXPECT_NEAR(t, Col("t")[r], 1e-9);
    EXPECT_EQ(p["accelerations"].size(), 0u);
    const auto pos = p["positions"].as<std::vector<double>>();
    const auto vel = p["velocities"].as<std::vector<double>>();
    const auto eff = p["effort"].as<std::vector<double>>();
    ASSERT_EQ(pos.size(), names.size());
    ASSERT_EQ(vel.size(), names.size());
    ASSERT_EQ(eff.size(), names.size());
    for (std::size_t j = 0; j < names.size(); ++j) {
      worst = std::max(worst, std::abs(pos[j] - Col("q:" + names[j])[r]));
      worst = std::max(worst, std::abs(vel[j] - Col("dq:" + names[j])[r]));
      worst = std::max(worst, std::abs(eff[j] - Col("tau:" + names[j])[r]));
    }
    const YAML::Node pose = poses[s];
    EXPECT_EQ(pose["time_from_start"]["nanosec"].as<long long>(),
              p["time_from_start"]["nanosec"].as<long long>());
    worst = std::max(worst, std::abs(pose["position"]["x"].as<double>() - Col("base_x")[r]));
    worst = std::max(worst, std::abs(pose["position"]["y"].as<double>() - Col("base_y")[r]));
    worst = std::max(worst, std::abs(pose["position"]["z"].as<double>() - Col("base_z")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["w"].as<double>() - Col("base_qw")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["x"].as<double>() - Col("base_qx")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["y"].as<double>() - Col("base_qy")[r]));
    worst = std::max(worst, std::abs(pose["orientation"]["z"].as<double>() - Col("base_qz")[r]));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST_F(ExportFiles, PositionsLieWithinTheirJointRanges) {
  const mjModel* m = Model().mj();
  int limited = 0;
  for (int j = 0; j < m->njnt; ++j) {
    if (!m->jnt_limited[j]) continue;
    const std::string name = mj_id2name(m, mjOBJ_JOINT, j);
    ++limited;
    const Vec q = Col("q:" + name);
    for (Eigen::Index s = 0; s < q.size(); ++s) {
      EXPECT_GE(q[s], m->jnt_range[2 * j]) << name << " sample " << s;
      EXPECT_LE(q[s], m->jnt_range[2 * j + 1]) << name << " sample " << s;
    }
  }
  EXPECT_EQ(limited, static_cast<int>(Model().joints().size()));
  // The one angle beyond its range is on the bound, and reported.
  const robot::Joint& over = Model().joints()[3];
  EXPECT_EQ(Col("q:" + over.name)[2], over.upper);
  EXPECT_EQ(result_->motion.clamped, 1);
  EXPECT_NEAR(result_->motion.max_clamp, kOver, 1e-12);
  EXPECT_EQ(csv_->Meta("clamped_positions"), "1");
  EXPECT_EQ(csv_->Meta("largest_clamp_joint"), over.name);
}

TEST_F(ExportFiles, KeyframesLoadWithTheCsvPositionsAndTheBox) {
  const robot::MjModelPtr m = robot::LoadMjcfFile(result_->keyframes);
  const mjModel* ref = Model().mj();
  ASSERT_EQ(m->nq, ref->nq);
  EXPECT_EQ(m->nbody, ref->nbody);
  EXPECT_EQ(m->ngeom, ref->ngeom);
  EXPECT_EQ(m->nu, ref->nu);
  EXPECT_EQ(m->nmocap, 1);
  ASSERT_EQ(m->nkey, csv_->data.rows());
  const char* base[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
  double worst = 0.0;
  for (int k = 0; k < m->nkey; ++k) {
    const int tick = result_->motion.ticks[static_cast<std::size_t>(k)];
    EXPECT_EQ(m->key_time[k], Col("t")[k]);
    const double* qpos = m->key_qpos + k * m->nq;
    for (int i = 0; i < 7; ++i) worst = std::max(worst, std::abs(qpos[i] - Col(base[i])[k]));
    for (std::size_t i = 0; i < Model().joints().size(); ++i) {
      const robot::Joint& j = Model().joints()[i];
      worst = std::max(worst, std::abs(qpos[j.qpos_adr] - Col("q:" + j.name)[k]));
      EXPECT_EQ(m->key_qvel[k * m->nv + j.dof_adr], Col("dq:" + j.name)[k]);
      EXPECT_EQ(m->key_ctrl[k * m->nu + j.actuator_id],
                log_->q_target(tick, static_cast<Eigen::Index>(i)));
    }
    for (int i = 0; i < 3; ++i) EXPECT_EQ(m->key_mpos[3 * k + i], (*box_)(tick, i));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(Export, TheModelsOwnKeysAreReplaced) {
  // A copy of the iCub with a key of its own and room for five.
  const fs::path dir = Scratch("own_keys");
  fs::copy_file(kSource / "models/icub/robot.yaml", dir / "robot.yaml");
  std::ifstream in(kSource / "models/icub/icub.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::size_t end = xml.rfind("</mujoco>");
  ASSERT_NE(end, std::string::npos);
  xml.insert(end, "<size nkey=\"5\"/><keyframe><key name=\"own\" time=\"9\"/></keyframe>\n");
  std::ofstream(dir / "icub.xml") << xml;
  const robot::RobotModel model = robot::RobotModel::Load(dir);
  ASSERT_EQ(model.mj()->nkey, 5);

  const RolloutLog log = SyntheticLog(model, 9);
  ExportOptions o;
  o.rate = 100.0;  // ticks 0, 2, 4, 6, 8
  const ExportResult r = ExportMotion(model, log, dir / "out", o);
  const robot::MjModelPtr m = robot::LoadMjcfFile(r.keyframes);
  ASSERT_EQ(m->nkey, 5);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(m->key_time[k], log.time[2 * k]);
  o.rate = 200.0 / 3.0;  // ticks 0, 3, 6, 8: fewer than the model's five
  const ExportResult r4 = ExportMotion(model, log, dir / "out4", o);
  EXPECT_EQ(robot::LoadMjcfFile(r4.keyframes)->nkey, 4);
  fs::remove_all(dir);
}

TEST(Export, ErrorsNameWhatIsWrong) {
  const fs::path dir = Scratch("errors");
  const RolloutLog log = SyntheticLog(Model(), 5);
  ExportOptions o;

  // The output folder is a file.
  std::ofstream(dir / "file") << "x";
  EXPECT_THAT(ErrorOf([&] { ExportMotion(Model(), log, dir / "file", o); }),
              HasSubstr((dir / "file").string() + ": cannot create the output folder"));
  EXPECT_THAT(ErrorOf([&] { ExportMotion(Model(), log, dir / "file" / "sub", o); }),
              HasSubstr((dir / "file" / "sub").string() + ": cannot create the output folder"));

  // A diverged roll-out.
  RolloutLog bad = log;
  bad.tau(4, 2) = NAN;  // tick 4 is a sample at 50 Hz
  EXPECT_THAT(ErrorOf([&] { ExportMotion(Model(), bad, dir / "nan", o); }),
              HasSubstr("actuator torque of joint " + Model().joints()[2].name + " at t = 0.02 s"));

  // Another robot's log.
  RolloutLog other = log;
  other.joint_names[0] = "elsewhere";
  EXPECT_THAT(ErrorOf([&] { ExportMotion(Model(), other, dir / "other", o); }),
              HasSubstr("not of this robot's model"));

  // A mocap track without a row per tick.
  const MatRM short_path = MatRM::Zero(2, 3);
  o.mocap.push_back({0, &short_path});
  EXPECT_THAT(ErrorOf([&] { ExportMotion(Model(), log, dir / "track", o); }),
              HasSubstr("mocap track 0"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wbmo::sim
