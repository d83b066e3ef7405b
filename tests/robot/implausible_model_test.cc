// Broken physics is refused or reported, never called "standing": RobotModel::Load rejects a
// non-positive or non-finite timestep, non-finite gravity and implausible masses naming the
// model file; MuJoCo's warnings during `model stand` make the verdict fail with the warning as
// its reason and write no MUJOCO_LOG.TXT; MuJoCo's errors become wbmo::Error.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/test_robot.h"
#include "wbmo/robot/mujoco_messages.h"
#include "wbmo/robot/standing.h"

namespace wbmo::robot {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using testing::ErrorOf;
using ::testing::HasSubstr;
using testing::Icub;
using testing::IcubDir;

// A copy of the shipped robot folder whose icub.xml has `from` replaced by `to`.
class EditedIcub {
 public:
  EditedIcub(const std::string& from, const std::string& to) {
    static int n = 0;
    dir_ = fs::temp_directory_path() /
           ("wbmo_robot_edit_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(dir_);
    fs::copy(IcubDir(), dir_, fs::copy_options::recursive);
    std::ifstream in(dir_ / "icub.xml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    const std::size_t at = xml.find(from);
    if (at == std::string::npos) throw Error("test: '" + from + "' not in icub.xml");
    xml.replace(at, from.size(), to);
    std::ofstream(dir_ / "icub.xml") << xml;
  }
  ~EditedIcub() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

struct Edit {
  const char* name;
  const char* from;
  const char* to;
  const char* key;
};

class ImplausibleModel : public ::testing::TestWithParam<Edit> {};

TEST_P(ImplausibleModel, LoadNamesTheModelFileAndTheKey) {
  const Edit& e = GetParam();
  const EditedIcub robot(e.from, e.to);
  const std::string err = ErrorOf([&] { RobotModel::Load(robot.dir()); });
  EXPECT_THAT(err, AllOf(HasSubstr((robot.dir() / "icub.xml").string()), HasSubstr(e.key)));
}

INSTANTIATE_TEST_SUITE_P(
    Robot, ImplausibleModel,
    ::testing::Values(
        Edit{"zero_timestep", "timestep=\"0.001\"", "timestep=\"0\"", "timestep"},
        Edit{"negative_timestep", "timestep=\"0.001\"", "timestep=\"-0.002\"", "timestep"},
        Edit{"nan_gravity", "gravity=\"0 0 -9.81\"", "gravity=\"0 0 nan\"", "gravity"},
        Edit{"huge_mass", "mass=\"5.09\"", "mass=\"1e308\"", "body"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(MujocoMessages, ErrorsBecomeExceptions) {
  InstallMujocoHandlers();
  EXPECT_THAT(ErrorOf([] { mju_error("boom"); }), HasSubstr("MuJoCo error: boom"));
}

TEST(MujocoMessages, AWarningFailsTheStandWithItsReasonAndWritesNoLogFile) {
  const RobotModel& model = Icub();
  mjModel* m = mj_copyModel(nullptr, model.mj());
  m->body_mass[model.mj()->jnt_bodyid[0]] = 1e308;  // what Load refuses, made in memory
  const fs::path cwd = fs::current_path();
  const fs::path tmp = fs::temp_directory_path() / ("wbmo_mjlog_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  fs::current_path(tmp);
  StandResult r;
  try {
    r = SimulateStanding(model, *m, 1.0);
  } catch (...) {
    fs::current_path(cwd);
    mj_deleteModel(m);
    throw;
  }
  fs::current_path(cwd);
  mj_deleteModel(m);
  EXPECT_FALSE(r.standing);
  EXPECT_THAT(r.reason, HasSubstr("MuJoCo warning"));
  EXPECT_LT(r.steps, 1000);  // stopped at the first warning
  EXPECT_FALSE(fs::exists(tmp / "MUJOCO_LOG.TXT"));
  fs::remove_all(tmp);
}

TEST(MujocoMessages, NanGravityIsNotStanding) {
  const RobotModel& model = Icub();
  mjModel* m = mj_copyModel(nullptr, model.mj());
  m->opt.gravity[2] = std::nan("");
  const StandResult r = SimulateStanding(model, *m, 0.5);
  mj_deleteModel(m);
  EXPECT_FALSE(r.standing);
  EXPECT_FALSE(r.reason.empty());
}

TEST(Standing, NoStepsIsAnErrorNotAVerdict) {
  const RobotModel& model = Icub();
  mjModel* m = mj_copyModel(nullptr, model.mj());
  m->opt.timestep = -0.002;
  EXPECT_THAT(ErrorOf([&] { SimulateStanding(model, *m, 1.0); }), HasSubstr("timestep"));
  m->opt.timestep = 0.0;
  EXPECT_THAT(ErrorOf([&] { SimulateStanding(model, *m, 1.0); }), HasSubstr("timestep"));
  mj_deleteModel(m);
  EXPECT_THAT(ErrorOf([&] { SimulateStanding(model, 1e-9); }), HasSubstr("steps"));
  EXPECT_THAT(ErrorOf([&] { SimulateStanding(model, 1e9); }), HasSubstr("3600"));
  EXPECT_THAT(ErrorOf([&] { SimulateStanding(model, std::nan("")); }), HasSubstr("seconds"));
  EXPECT_TRUE(SimulateStanding(model, 0.5).reason.empty());
}

}  // namespace
}  // namespace wbmo::robot
