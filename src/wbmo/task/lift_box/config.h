// The lift-box experiment's config (configs/lift_box.yaml): what the paper's Section IV fixes
// (demonstrations, ProMPs, trajectories, optimized variables, controller, roll-out,
// thresholds, payload, cost weights) and the campaign section read by bench::.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wbmo/common/error.h"
#include "wbmo/common/yaml.h"
#include "wbmo/control/controller.h"
#include "wbmo/promp/promp.h"
#include "wbmo/retarget/retarget.h"
#include "wbmo/sim/physics.h"
#include "wbmo/sim/rollout.h"
#include "wbmo/task/lift_box/simulation.h"

namespace wbmo::task {

// ---- Config ---------------------------------------------------------------------------------

// The optimized weights of one trajectory (paper Eq. 14): all n_bf weights, each in
// [lower, upper].
struct Variable {
  std::string trajectory;
  double lower = 0.0;
  double upper = 0.0;
};

struct LiftBoxConfig {
  std::filesystem::path file;             // the config file (errors and relative paths)
  std::filesystem::path robot;            // robot.yaml or its folder
  std::filesystem::path manifest;         // demonstrations manifest
  retarget::RetargetOptions retargeting;  // Eq. 10 options (samples, chains per quantity)
  promp::FitOptions promp;                // n_bf, width, ridge, covariance prior
  // ProMP trajectories in order, and the task axes each drives (Eqs. 11-12: hand_x and
  // hand_z drive both hands).
  std::vector<std::string> trajectories;
  struct ChannelSpec {
    std::string task;
    int axis = 0;
    std::string trajectory;
  };
  std::vector<ChannelSpec> channels;
  std::vector<Variable> variables;       // Eq. 14, in order: x = [w_waist_z; w_com_x]
  control::ControllerConfig controller;  // stack (Eq. 4), tasks, gains, control period
  double physics_dt = 0.001;             // s, must equal the model's timestep
  sim::RolloutOptions rollout;           // periods, duration, hold (the simulator's)
  // rollout.physics: MuJoCo settings applied over the model file's (none = the file's).
  sim::PhysicsOptions physics;
  SceneOptions scene;                    // blend, grasp region, payload, fall criteria
  double return_z_min = 0.40;            // Eq. 17, m
  double fall_penalty = 0.1;             // m of the stand margin per whole roll-out lost to a fall
  std::map<std::string, double> group_weights;  // v_i of Eq. 13 per joint group
  double default_weight = 1.0;                  // v_i of joints in no weighted group
  bool count_limit_torques = true;  // Eq. 13's tau includes the joint-limit constraint torques
  bool directional_margins = true;  // standing margins per side (header comment) or one
  // The experiment as read (the whole config without its campaign section, a variant's
  // overrides applied), as canonical YAML text: comments and layout do not count. What a
  // campaign's fingerprint covers of the config (bench::LiftBoxSource::Fingerprint).
  std::string experiment;
  // A variant's `overrides:` (dotted key -> value, applied to the base), as YAML text, for
  // the reports; empty for a whole experiment.
  std::string overrides;
  // Combined initial sets in config order: name -> manifest groups.
  std::vector<std::pair<std::string, std::vector<std::string>>> combined_sets;
  bool single_demo_sets = true;  // every demonstration is also a set (its id)
  // Where keys were, for errors found later (e.g. physics_dt vs the model): key -> context.
  std::map<std::string, ErrorContext> where;

  ErrorContext Where(const std::string& key) const;
};

// Who reads the campaign section (`optimization:`: algorithms, budgets, seeds): bench's
// campaign loader. Without a reader the section is accepted unread (a roll-out needs none).
using CampaignSectionReader = std::function<void(const YamlMap& optimization)>;

// Loads and validates configs/lift_box.yaml, reading the file once. Unknown keys and
// out-of-range values throw wbmo::Error naming the file, line and key. The `controller`
// section is control::'s (control::LoadControllerConfig; its control_period is the roll-out's
// control tick); `optimization` goes to `campaign`. A file with a `base: <experiment.yaml>`
// key holds only `optimization` and optional `overrides:`: the base's experiment with other
// campaign budgets (configs/quick.yaml) or named keys changed (configs/ablation/); `file` is
// then the base's path.
LiftBoxConfig LoadLiftBoxConfig(const std::filesystem::path& file,
                                const CampaignSectionReader& campaign = {});
// The same on a loaded root mapping (which the caller may have read for other keys).
LiftBoxConfig ParseLiftBoxConfig(const YamlMap& root, const CampaignSectionReader& campaign = {});

}  // namespace wbmo::task
