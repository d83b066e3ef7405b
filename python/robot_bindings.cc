// The robot model: wbmo.Robot (src/wbmo/robot/robot_model.h).
#include <memory>

#include <fmt/format.h>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "wbmo/common/error.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::python {

using robot::RobotModel;

void BindRobot(py::module_& m) {
  py::class_<RobotModel, std::shared_ptr<RobotModel>>(m, "Robot", R"doc(A robot model: robot.yaml
(frame roles, joint groups, limits, home posture, retargeting chains) and the MuJoCo model it
names (MJCF or URDF). Constant after loading; `wbmo model info` prints the same description.

World frame: origin on the floor midway between the soles at home, X forward, Z up; m, rad,
N m, kg.)doc")
      .def_static(
          "load",
          [](const py::object& path) {
            const std::string file = PathArg(path);
            py::gil_scoped_release release;
            return std::make_shared<RobotModel>(RobotModel::Load(file));
          },
          py::arg("path"),
          R"doc(Loads a robot from its folder or its robot.yaml (e.g. 'models/icub').

Raises: wbmo.Error naming the file, line and key of what is wrong.)doc")
      .def_property_readonly("name", &RobotModel::name, "robot name (robot.yaml)")
      .def_property_readonly("yaml_file", &RobotModel::yaml_file, "the robot.yaml read")
      .def_property_readonly("model_file", &RobotModel::model_file, "the MJCF/URDF it names")
      .def_property_readonly("nq", &RobotModel::nq, "MuJoCo qpos size (floating base included)")
      .def_property_readonly("nv", &RobotModel::nv, "MuJoCo qvel size")
      .def_property_readonly("timestep", &RobotModel::timestep, "physics step, s")
      .def_property_readonly("mass", &RobotModel::Mass, "total mass, kg")
      .def_property_readonly("height", &RobotModel::height, "standing height at home, m")
      .def_property_readonly("com_height", &RobotModel::com_height, "Z of the CoM at home, m")
      .def_property_readonly("home_com", &RobotModel::home_com, "p_W_com at home (3,), m")
      .def_property_readonly(
          "home_qpos",
          [](py::object self) { return View(self.cast<const RobotModel&>().home_qpos(), self); },
          "home posture (nq,): base position (m), base quaternion (w, x, y, z), joint angles (rad)")
      .def_property_readonly(
          "joint_names",
          [](const RobotModel& r) {
            std::vector<std::string> names;
            for (const auto& j : r.joints()) names.push_back(j.name);
            return names;
          },
          "actuated hinge joints, in qpos order")
      .def_property_readonly(
          "joints",
          [](const RobotModel& r) {
            py::list out;
            for (const auto& j : r.joints()) {
              py::dict d;
              d["name"] = j.name;
              d["lower"] = j.lower;
              d["upper"] = j.upper;
              d["velocity_limit"] = j.velocity_limit;
              d["torque_limit"] = j.torque_limit;
              d["kp"] = j.kp;
              d["kv"] = j.kv;
              d["groups"] = j.groups;
              d["qpos_adr"] = j.qpos_adr;
              d["dof_adr"] = j.dof_adr;
              out.append(d);
            }
            return out;
          },
          "one dict per actuated joint: name, lower/upper (rad), velocity_limit (rad/s), "
          "torque_limit (N m), kp (N m/rad), kv (N m s/rad), groups, qpos_adr, dof_adr")
      .def_property_readonly("frames", &RobotModel::frames, "{frame role: MuJoCo site name}")
      .def_property_readonly(
          "groups",
          [](const RobotModel& r) {
            py::dict out;
            for (const auto& g : r.GroupNames()) {
              std::vector<std::string> names;
              for (const int i : r.GroupJoints(g))
                names.push_back(r.joints()[static_cast<std::size_t>(i)].name);
              out[py::str(g)] = names;
            }
            return out;
          },
          "{joint group: its joints' names}")
      .def_property_readonly("chains", &RobotModel::chains,
                             "{retargeting chain (leg, arm, trunk): its points}")
      .def("chain_length", &RobotModel::ChainLength, py::arg("chain"),
           "summed distances of a chain's points at home, m (Eq. 10's robot lengths)")
      .def("__repr__", [](const RobotModel& r) {
        return fmt::format("<wbmo.Robot {}: {:.2f} kg, {:.3f} m, {} joints>", r.name(), r.Mass(),
                           r.height(), r.joints().size());
      });
}

}  // namespace wbmo::python
