// Retargeting (Eq. 10): wbmo.Demonstration, retarget, retarget_manifest
// (src/wbmo/retarget/retarget.h, demonstration.h, manifest.h).
#include <memory>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "mocap_args.h"
#include "wbmo/common/error.h"
#include "wbmo/retarget/manifest.h"
#include "wbmo/retarget/retarget.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::python {

using retarget::Demonstration;

namespace {

// robot: a wbmo.Robot or the path of a robot folder / robot.yaml.
std::shared_ptr<robot::RobotModel> RobotOf(const py::object& robot) {
  if (py::isinstance<robot::RobotModel>(robot))
    return robot.cast<std::shared_ptr<robot::RobotModel>>();
  return std::make_shared<robot::RobotModel>(robot::RobotModel::Load(PathArg(robot)));
}

retarget::RetargetOptions RetargetOptionsOf(int samples, const std::string& hands_relative_to) {
  retarget::RetargetOptions o;
  o.samples = samples;
  if (samples < 2) Fail({"", 0, "samples"}, "expected at least 2 phase samples, got {}", samples);
  if (hands_relative_to == "pelvis")
    o.hands_frame = retarget::HandsFrame::kPelvis;
  else if (hands_relative_to == "floor")
    o.hands_frame = retarget::HandsFrame::kFloor;
  else
    Fail({"", 0, "hands_relative_to"}, "expected 'pelvis' or 'floor', got '{}'", hands_relative_to);
  return o;
}

// The selected window: a LiftWindow as given, or the single lift a spec selects.
mocap::LiftWindow WindowOf(const mocap::Recording& rec, const mocap::SkeletonRoles& roles,
                           const py::object& window, std::optional<double> max_foot_motion) {
  if (py::isinstance<mocap::LiftWindow>(window)) return window.cast<mocap::LiftWindow>();
  const std::string spec = window.cast<std::string>();
  const ErrorContext where{"", 0, "--window"};  // the CLI's context, the CLI's message
  const auto lifts = mocap::SelectLifts(rec, roles, mocap::ParseWindowSpec(spec, where),
                                        LiftOptionsOf(max_foot_motion), where);
  if (lifts.size() > 1) {
    std::string list;
    for (const auto& w : lifts) list += (list.empty() ? "" : "; ") + w.Describe();
    Fail(where,
         "'{}' selects {} lifts of {} ({}): give 'auto@T', 'T0:T1' or one LiftWindow of "
         "lift_windows()",
         spec, lifts.size(), rec.source.string(), list);
  }
  return lifts.front();
}

// {body point: view of its 3 x N array}.
py::dict PointArrays(const std::map<std::string, Eigen::Matrix3Xd>& arrays, py::handle self) {
  py::dict out;
  for (const auto& [name, a] : arrays) out[py::str(name)] = View(a, self);
  return out;
}

}  // namespace

void BindRetarget(py::module_& m) {
  py::class_<Demonstration>(m, "Demonstration", R"doc(One retargeted lift (Eq. 10): the robot's
and the human's positions of each body point (waist, com, lhand, rhand) over the phase
z in [0, 1].

robot_positions are the robot's references in its world frame (floor, midway between the
soles at home, X forward, Z up), human_positions the human's in the demonstration's floor
frame, unscaled; both 3 x N arrays in m (views, no copies). The CSV form (save/load) is the
one `wbmo retarget --out` writes and `wbmo promp fit` reads.)doc")
      .def_readonly("id", &Demonstration::id,
                    "name: the manifest id (r1, s3, ...) or the file stem")
      .def_readonly("source", &Demonstration::source, "recording file")
      .def_readonly("robot", &Demonstration::robot, "robot name")
      .def_readonly("group", &Demonstration::group, "'straight', 'bent' or '' (no manifest)")
      .def_readonly("picking_hand", &Demonstration::picking_hand, "'left' or 'right'")
      .def_readonly("com_source", &Demonstration::com_source, "'file' or 'de Leva 1996'")
      .def_readonly("duration", &Demonstration::duration, "of the window, s")
      .def_property_readonly(
          "window", [](const Demonstration& d) { return std::pair<double, double>(d.t0, d.t1); },
          "(t0, t1) in the recording, s")
      .def_readonly("frame_rate", &Demonstration::frame_rate,
                    "Hz the recording was timed at (0 = unknown)")
      .def_readonly("ratios", &Demonstration::ratio,
                    "Eq. 10's k = robot / human length, per chain (leg, arm, trunk) and per "
                    "quantity (waist, com, hands)")
      .def_readonly("human_length", &Demonstration::human_length, "chain -> m")
      .def_readonly("robot_length", &Demonstration::robot_length, "chain -> m")
      .def_readonly("chains", &Demonstration::chains, "quantity -> 'arm+trunk', ...")
      .def_property_readonly("samples", &Demonstration::samples, "N phase samples")
      .def_property_readonly(
          "phase",
          [](py::object self) { return View(self.cast<const Demonstration&>().phase, self); },
          "z_k = k / (N - 1), (N,)")
      .def_property_readonly(
          "robot_positions",
          [](py::object self) {
            return PointArrays(self.cast<const Demonstration&>().robot_position, self);
          },
          "{body point: robot reference, 3 x N, m}")
      .def_property_readonly(
          "human_positions",
          [](py::object self) {
            return PointArrays(self.cast<const Demonstration&>().human_position, self);
          },
          "{body point: human position, 3 x N, m}")
      .def_property_readonly(
          "columns", [](const Demonstration&) { return retarget::DemonstrationColumns(); },
          "the CSV columns: phase, waist_x .. rhand_z, human_waist_x .. human_rhand_z")
      .def("column", &Demonstration::Column, py::arg("name"),
           "one CSV column (N,), e.g. 'waist_z', 'human_lhand_x'")
      .def(
          "save",
          [](const Demonstration& d, const py::object& path) {
            retarget::SaveDemonstration(PathArg(path), d);
          },
          py::arg("path"), "writes the CSV of `wbmo retarget --out`")
      .def_static(
          "load", [](const py::object& path) { return retarget::LoadDemonstration(PathArg(path)); },
          py::arg("path"), "reads a demonstration CSV (wbmo.Error naming the file when malformed)")
      .def("__repr__", [](const Demonstration& d) {
        return fmt::format("<wbmo.Demonstration {} ({}): {:.3f}-{:.3f} s, {} samples, {} hand>",
                           d.id, d.source, d.t0, d.t1, d.samples(), d.picking_hand);
      });

  m.def(
      "retarget",
      [](const mocap::Recording& rec, const py::object& robot, const py::object& window,
         int samples, const std::string& hands_relative_to, const py::object& roles,
         std::optional<double> max_foot_motion) {
        const auto model = RobotOf(robot);
        const retarget::RetargetOptions options = RetargetOptionsOf(samples, hands_relative_to);
        const mocap::SkeletonRoles r = RolesOf(rec, roles);
        const mocap::LiftWindow w = WindowOf(rec, r, window, max_foot_motion);
        py::gil_scoped_release release;
        return retarget::Retarget(rec, r, w, retarget::RobotTargetsOf(*model), options);
      },
      py::arg("recording"), py::arg("robot"), py::kw_only(), py::arg("window") = "auto",
      py::arg("samples") = 100, py::arg("hands_relative_to") = "pelvis",
      py::arg("roles") = py::none(), py::arg("max_foot_motion") = py::none(),
      R"doc(Retargets one lift of a recording to a robot by limb ratios (Eq. 10), as
`wbmo retarget FILE --robot ROBOT --window WINDOW` does (the same numbers).

Args:
  recording: a wbmo.Recording (read_recording).
  robot: a wbmo.Robot or the path of a robot folder / robot.yaml.
  window: a wbmo.LiftWindow, or a spec selecting exactly one lift: 'auto', 'auto@T', 'T0:T1'
    (s).
  samples: N phase samples.
  hands_relative_to: 'pelvis' (Eq. 10's base link, the experiment's) or 'floor'.
  roles, max_foot_motion: as for detect_lifts.

Returns: a wbmo.Demonstration (phase; robot and human positions, 3 x N per body point; ratios).
Raises: wbmo.Error when the window selects nothing or several lifts, or a chain is missing.)doc");

  m.def(
      "retarget_manifest",
      [](const py::object& manifest, const py::object& robot, int samples,
         const std::string& hands_relative_to) {
        const auto model = RobotOf(robot);
        const retarget::RetargetOptions options = RetargetOptionsOf(samples, hands_relative_to);
        const std::string file = PathArg(manifest);
        py::gil_scoped_release release;
        const retarget::Manifest mf = retarget::LoadManifest(file);
        const retarget::RobotTargets targets = retarget::RobotTargetsOf(*model);
        std::vector<Demonstration> demos;
        for (const auto& e : mf.entries)
          demos.push_back(retarget::MakeDemonstration(e, targets, options));
        return demos;
      },
      py::arg("manifest"), py::arg("robot"), py::kw_only(), py::arg("samples") = 100,
      py::arg("hands_relative_to") = "pelvis",
      R"doc(Every demonstration of a manifest (e.g. data/demos/manifest.yaml), as
`wbmo retarget --manifest MANIFEST --robot ROBOT` does: list of wbmo.Demonstration with id
and group set.)doc");
}

}  // namespace wbmo::python
