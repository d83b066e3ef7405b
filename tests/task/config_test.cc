// configs/lift_box.yaml: the paper's values load; bad configs give errors naming the key.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"
#include <yaml-cpp/yaml.h>

#include "wbmo/task/lift_box.h"

namespace wbmo::task {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::filesystem::path kConfig =
    std::filesystem::path(WBMO_SOURCE_DIR) / "configs/lift_box.yaml";

// Loads the shipped config with its controller file embedded as the `controller:` mapping
// (the other form the loader takes), lets `edit` change it, and parses the result (as if it
// were a file in configs/, so relative paths still resolve).
LiftBoxConfig LoadEdited(const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::LoadFile(kConfig.string());
  root["controller"] =
      YAML::LoadFile((kConfig.parent_path() / root["controller"].as<std::string>()).string());
  edit(root);
  YAML::Emitter out;
  out << root;
  return ParseLiftBoxConfig(YamlMap::LoadString(out.c_str(), kConfig.string()));
}

std::string ErrorOf(const std::function<void(YAML::Node&)>& edit) {
  return wbmo::ErrorOf([&] { LoadEdited(edit); });
}

TEST(LiftBoxConfig, ShippedConfigHasThePapersValues) {
  const LiftBoxConfig c = LoadLiftBoxConfig(kConfig);
  EXPECT_EQ(c.promp.n_bf, 5);
  EXPECT_EQ(c.trajectories, (std::vector<std::string>{"waist_z", "com_x", "rhand_x", "rhand_z"}));
  ASSERT_EQ(c.channels.size(), 6u);
  // Eqs. 11-12: rhand_x and rhand_z drive both hands.
  int hand_channels = 0;
  for (const auto& ch : c.channels) hand_channels += ch.trajectory.rfind("rhand_", 0) == 0;
  EXPECT_EQ(hand_channels, 4);
  ASSERT_EQ(c.variables.size(), 2u);
  EXPECT_EQ(c.variables[0].trajectory, "waist_z");
  EXPECT_EQ(c.variables[0].lower, 0.0);
  EXPECT_EQ(c.variables[0].upper, 1.0);
  EXPECT_EQ(c.variables[1].trajectory, "com_x");
  EXPECT_EQ(c.variables[1].lower, -0.5);
  EXPECT_EQ(c.variables[1].upper, 0.5);
  EXPECT_EQ(c.scene.grasp.x_min, 0.15);
  EXPECT_EQ(c.scene.grasp.z_max, 0.30);
  EXPECT_EQ(c.return_z_min, 0.40);
  EXPECT_EQ(c.scene.payload_mass, 1.0);
  EXPECT_EQ(c.physics_dt, 0.001);
  EXPECT_EQ(c.group_weights.at("hips"), 5.0);
  EXPECT_EQ(c.group_weights.at("torso"), 5.0);
  EXPECT_EQ(c.group_weights.at("shoulders"), 5.0);
  EXPECT_EQ(c.group_weights.at("knees"), 0.1);
  EXPECT_EQ(c.group_weights.at("ankles"), 0.1);
  EXPECT_EQ(c.default_weight, 1.0);
  ASSERT_EQ(c.combined_sets.size(), 3u);
  EXPECT_EQ(c.combined_sets[0].first, "r_all");
  EXPECT_EQ(c.combined_sets[0].second, (std::vector<std::string>{"straight"}));
  EXPECT_EQ(c.combined_sets[2].first, "all");
  EXPECT_EQ(c.retargeting.samples, 100);
  EXPECT_EQ(c.controller.stack.num_levels(), 2);
  EXPECT_EQ(c.controller.stack_expression,
            "(LeftFoot + RightFoot + Head + Waist) / (LeftHand + RightHand + CoM)");
  EXPECT_EQ(c.rollout.control_period, c.controller.control_period);
  EXPECT_TRUE(std::filesystem::exists(c.robot)) << c.robot;
}

TEST(LiftBoxConfig, UnknownKeysAreErrorsNamingTheKey) {
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["robt"] = "x"; }), HasSubstr("robt: unknown key"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["rollout"]["duraton"] = 3; }),
              HasSubstr("rollout.duraton: unknown key"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["thresholds"]["grasp"]["y_min"] = 0; }),
              HasSubstr("thresholds.grasp.y_min: unknown key"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["variables"][0]["scale"] = 1; }),
              HasSubstr("variables[0].scale: unknown key"));
}

TEST(LiftBoxConfig, MissingAndOutOfRangeValuesAreErrorsNamingTheKey) {
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["rollout"].remove("duration"); }),
              HasSubstr("rollout.duration: required key is missing"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["rollout"]["duration"] = -1; }),
              HasSubstr("rollout.duration: value -1 is outside"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["payload"]["mass"] = "heavy"; }),
              HasSubstr("payload.mass: expected a number"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["promp"]["n_basis"] = 0; }),
              HasSubstr("promp.n_basis: expected an integer in [1, 64]"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["controller"]["control_period"] = 0.0025; }),
              HasSubstr("controller.control_period: 0.0025 s is not a whole multiple"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["variables"][1]["upper"] = -0.6; }),
              HasSubstr("variables[1].upper: expected upper > lower"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["thresholds"]["standing"]["max_waist_tilt_deg"] = 0; }),
              HasSubstr("thresholds.standing.max_waist_tilt_deg: value 0 is outside"));
}

TEST(LiftBoxConfig, PhysicsBlockOverridesOnlyTheKeysGiven) {
  const LiftBoxConfig none = LoadEdited([](YAML::Node& r) { r["rollout"].remove("physics"); });
  EXPECT_TRUE(none.physics.empty());
  const LiftBoxConfig c = LoadEdited([](YAML::Node& r) {
    r["rollout"]["physics"] = YAML::Load(
        "{solver: CG, iterations: 20, tolerance: 1.0e-6, noslip_iterations: 2, cone: elliptic, "
        "jacobian: sparse, warmstart: false, integrator: implicit, timestep: 0.001}");
  });
  EXPECT_EQ(c.physics.solver, mjSOL_CG);
  EXPECT_EQ(c.physics.iterations, 20);
  EXPECT_EQ(c.physics.tolerance, 1e-6);
  EXPECT_EQ(c.physics.noslip_iterations, 2);
  EXPECT_EQ(c.physics.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(c.physics.jacobian, mjJAC_SPARSE);
  EXPECT_EQ(c.physics.warmstart, false);
  EXPECT_EQ(c.physics.integrator, mjINT_IMPLICIT);
  EXPECT_EQ(c.physics.timestep, 0.001);
  const LiftBoxConfig one =
      LoadEdited([](YAML::Node& r) { r["rollout"]["physics"] = YAML::Load("{iterations: 7}"); });
  EXPECT_EQ(one.physics.iterations, 7);
  EXPECT_FALSE(one.physics.solver.has_value());
  EXPECT_FALSE(one.physics.tolerance.has_value());
}

TEST(LiftBoxConfig, BadPhysicsValuesAreErrorsNamingTheKey) {
  auto physics = [](const char* yaml) {
    return ErrorOf([yaml](YAML::Node& r) { r["rollout"]["physics"] = YAML::Load(yaml); });
  };
  EXPECT_THAT(physics("{solver: Jacobi}"),
              HasSubstr("rollout.physics.solver: unknown 'Jacobi': expected PGS, CG or Newton"));
  EXPECT_THAT(physics("{iterations: -3}"),
              HasSubstr("rollout.physics.iterations: value -3 is outside"));
  EXPECT_THAT(physics("{iterations: 2.5}"),
              HasSubstr("rollout.physics.iterations: expected an integer"));
  EXPECT_THAT(physics("{cone: round}"), HasSubstr("rollout.physics.cone: unknown 'round'"));
  EXPECT_THAT(physics("{jacobian: full}"), HasSubstr("rollout.physics.jacobian: unknown"));
  EXPECT_THAT(physics("{integrator: RK4}"), HasSubstr("rollout.physics.integrator: unknown"));
  EXPECT_THAT(physics("{tolerance: -1}"), HasSubstr("rollout.physics.tolerance: value -1"));
  EXPECT_THAT(physics("{noslip_iterations: -1}"),
              HasSubstr("rollout.physics.noslip_iterations: value -1"));
  EXPECT_THAT(physics("{ls_iterations: 10}"),
              HasSubstr("rollout.physics.ls_iterations: unknown key"));
  EXPECT_THAT(physics("{solver: cg}"), HasSubstr(kConfig.string()));
}

TEST(LiftBoxConfig, BadMappingsAreErrorsNamingTheKey) {
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["trajectories"]["com_x"][0] = "CoM.w"; }),
              HasSubstr("trajectories.com_x: 'CoM.w' is not a task axis"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["trajectories"]["com_x"][0] = "Elbow.x"; }),
              HasSubstr("the controller has no Elbow task controlling axis x"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["trajectories"]["com_x"][0] = "Waist.z"; }),
              HasSubstr("task axis 'Waist.z' is driven twice"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["variables"][1]["trajectory"] = "elbow"; }),
              HasSubstr("variables[1].trajectory: 'elbow' is not one of the trajectories"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["controller"] = YAML::Load("[1, 2]"); }),
              HasSubstr("controller: expected a mapping"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["controller"] = "no_such_controller.yaml"; }),
              HasSubstr("controller: cannot open"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["controller"]["tasks"]["CoM"]["gian"] = 1; }),
              HasSubstr("controller.tasks.CoM.gian: unknown key"));
  // A trajectory on an axis the controller does not drive.
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["trajectories"]["com_x"][0] = "CoM.z"; }),
              HasSubstr("com_x drives CoM.z, but the controller has no CoM task controlling"));
}

// The campaign section's text as the loader hands it to its reader.
CampaignSectionReader Keep(std::string* text) {
  return [text](const YamlMap& section) {
    YAML::Emitter e;
    e << section.node();
    *text = e.c_str();
  };
}

TEST(LiftBoxConfig, TheControllerIsItsOwnFileOrAnEmbeddedMapping) {
  const LiftBoxConfig file = LoadLiftBoxConfig(kConfig);
  const LiftBoxConfig embedded = LoadEdited([](YAML::Node&) {});
  EXPECT_EQ(file.controller.stack_expression, embedded.controller.stack_expression);
  EXPECT_EQ(file.controller.regularization, embedded.controller.regularization);
  ASSERT_EQ(file.controller.tasks.size(), embedded.controller.tasks.size());
  for (std::size_t i = 0; i < file.controller.tasks.size(); ++i)
    EXPECT_EQ(file.controller.tasks[i].name, embedded.controller.tasks[i].name);
  // An error in the controller file names that file.
  const fs::path dir = fs::temp_directory_path() / ("wbmo_ctrl_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  YAML::Node root = YAML::LoadFile(kConfig.string());
  YAML::Node ctrl = YAML::LoadFile((kConfig.parent_path() / "controller_s1.yaml").string());
  ctrl["control_period"] = 0.0025;
  root["controller"] = "broken_controller.yaml";
  root["robot"] = (kConfig.parent_path() / root["robot"].as<std::string>()).string();
  root["demonstrations"]["manifest"] =
      (kConfig.parent_path() / root["demonstrations"]["manifest"].as<std::string>()).string();
  YAML::Emitter a, b;
  a << root;
  b << ctrl;
  std::ofstream(dir / "experiment.yaml") << a.c_str();
  std::ofstream(dir / "broken_controller.yaml") << b.c_str();
  try {
    LoadLiftBoxConfig(dir / "experiment.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken_controller.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("control_period"));
  }
  fs::remove_all(dir);
}

TEST(LiftBoxConfig, QuickConfigIsTheSameExperiment) {
  std::string full_campaign, quick_campaign;
  const LiftBoxConfig full = LoadLiftBoxConfig(kConfig, Keep(&full_campaign));
  const LiftBoxConfig quick =
      LoadLiftBoxConfig(kConfig.parent_path() / "quick.yaml", Keep(&quick_campaign));
  EXPECT_EQ(quick.file, full.file);  // the experiment is the base's
  EXPECT_EQ(quick.robot, full.robot);
  EXPECT_EQ(quick.manifest, full.manifest);
  EXPECT_EQ(quick.scene.payload_mass, full.scene.payload_mass);
  EXPECT_EQ(quick.experiment, full.experiment);
  EXPECT_THAT(full.experiment, Not(HasSubstr("optimization")));
  ASSERT_FALSE(quick_campaign.empty());
  EXPECT_NE(full_campaign, quick_campaign);  // only the budgets differ
}

TEST(LiftBoxConfig, VariantChangesOnlyTheCampaignAndItsNamedOverrides) {
  const fs::path dir = fs::temp_directory_path() / ("wbmo_variant_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto variant = [&](const std::string& text) {
    const fs::path file = dir / "variant.yaml";
    std::ofstream(file) << text;
    try {
      LoadLiftBoxConfig(file);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = kConfig.string();
  EXPECT_THAT(variant("base: " + base + "\npayload: {mass: 2}\noptimization: {}\n"),
              HasSubstr("payload: unknown key"));
  EXPECT_THAT(variant("base: " + base + "\n"), HasSubstr("optimization"));
  EXPECT_THAT(variant("base: nowhere.yaml\noptimization: {}\n"),
              HasSubstr("variant.yaml:1: base: '"));
  EXPECT_THAT(variant("base: nowhere.yaml\noptimization: {}\n"), HasSubstr("does not exist"));
  EXPECT_THAT(variant("base: " + dir.string() + "\noptimization: {}\n"),
              HasSubstr("base: '" + dir.string() + "' is a directory"));
  std::ofstream(dir / "first.yaml") << "base: " << base << "\noptimization: {}\n";
  EXPECT_THAT(variant("base: first.yaml\noptimization: {}\n"),
              HasSubstr("must be a whole experiment"));
  // An ablation's overrides name keys of the base; the parent of a new key must exist.
  EXPECT_THAT(variant("base: " + base + "\noverrides: {nosuch.key: 1}\noptimization: {}\n"),
              HasSubstr("overrides.nosuch.key: the base has no key 'nosuch'"));
  EXPECT_THAT(variant("base: " + base + "\noverrides: {payload.mass: -1}\noptimization: {}\n"),
              HasSubstr("payload.mass"));  // the overridden value is validated as the base's
  EXPECT_EQ(variant("base: " + base + "\noverrides: {payload.mass: 2}\noptimization: {}\n"),
            "no error");
  std::ofstream(dir / "variant.yaml")
      << "base: " << base << "\noverrides: {payload.mass: 2}\noptimization: {}\n";
  const LiftBoxConfig changed = LoadLiftBoxConfig(dir / "variant.yaml");
  EXPECT_EQ(changed.scene.payload_mass, 2.0);
  EXPECT_THAT(changed.overrides, HasSubstr("payload.mass: 2"));
  EXPECT_EQ(LoadLiftBoxConfig(kConfig).scene.payload_mass, 1.0);
  fs::remove_all(dir);
}

TEST(LiftBoxConfig, MissingFileIsAnError) {
  EXPECT_THROW(LoadLiftBoxConfig("/nonexistent/lift_box.yaml"), Error);
}

TEST(LiftBoxConfig, NewModelKeysRejectBadValuesNamingTheKey) {
  EXPECT_THAT(ErrorOf([](YAML::Node& r) {
                r["demonstrations"]["retargeting"]["hands_relative_to"] = "chest";
              }),
              HasSubstr("demonstrations.retargeting.hands_relative_to: expected pelvis or floor"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["thresholds"]["standing"]["margins"] = "both"; }),
              HasSubstr("thresholds.standing.margins: expected directional or combined"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["payload"]["in_com"] = "maybe"; }),
              HasSubstr("payload.in_com"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["cost"]["limit_torques"] = 3.5; }),
              HasSubstr("cost.limit_torques"));
}

TEST(LiftBoxConfig, ReferencedPathsAreNamedAtTheirKeys) {
  // A manifest that is a directory, a robot that does not exist: the error names the key.
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["demonstrations"]["manifest"] = "../data"; }),
              HasSubstr("demonstrations.manifest: '"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["demonstrations"]["manifest"] = "../data"; }),
              HasSubstr("is a directory"));
  EXPECT_THAT(ErrorOf([](YAML::Node& r) { r["robot"] = "../models/nobody"; }),
              HasSubstr("robot: '"));
}

TEST(LiftBoxConfig, CostGroupsAreTheRobotsGroups) {
  // Group names come from robot.yaml (a robot with other names works): an unknown one is an
  // error at the cost.weights key that lists the robot's groups.
  LiftBoxConfig c = LoadEdited([](YAML::Node& r) { r["cost"]["weights"]["hipz"] = 5; });
  const robot::RobotModel model = robot::RobotModel::Load(c.robot);
  try {
    JointWeights(c, model);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cost.weights"));
    EXPECT_THAT(e.what(), HasSubstr("unknown joint group 'hipz'"));
    EXPECT_THAT(e.what(), HasSubstr("knees"));
  }
}

}  // namespace
}  // namespace wbmo::task
