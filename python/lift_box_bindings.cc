// The lift-box task: wbmo.LiftBox (src/wbmo/task/lift_box/evaluator.h), as `wbmo rollout`
// evaluates it.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "lift_box.h"
#include "wbmo/bench/lift_box_problem.h"
#include "wbmo/common/error.h"
#include "wbmo/common/json.h"

namespace wbmo::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The optimization vector x (Eq. 14) from what evaluate() accepts: an array of dimension()
// numbers (a view of a contiguous float64 array, else a converted copy), a {name: value} dict or
// the path of a weights JSON file (the reader of `wbmo rollout --weights`, the same messages).
class WeightsArg {
 public:
  // w None: the set's start point (its ProMP mean weights).
  WeightsArg(const task::LiftBoxTask& t, const std::string& set, const py::object& w) {
    const auto n = static_cast<py::ssize_t>(t.dimension());
    const std::string names = fmt::format("{}", fmt::join(t.variable_names(), ", "));
    if (w.is_none()) {
      owned_ = t.StartPoint(set);
      return;
    }
    if (py::isinstance<py::str>(w) || py::hasattr(w, "__fspath__")) {
      const std::string file = PathArg(w);
      owned_ = ReadNamedValues(LoadJsonFile(file), t.variable_names(), file);
      return;
    }
    if (py::isinstance<py::dict>(w)) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [key, value] : w.cast<py::dict>()) {
        const std::string k = py::str(key).cast<std::string>();
        if ((py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) &&
            !py::isinstance<py::bool_>(value))
          j[k] = value.cast<double>();
        else
          j[k] = py::repr(value).cast<std::string>();
      }
      owned_ = ReadNamedValues(j, t.variable_names(), "weights");
      return;
    }
    array_ = Array::ensure(w);
    if (!array_.ptr())
      Fail({"", 0, "weights"},
           "expected an array of {} numbers ({}), a {{name: value}} dict or a weights JSON file, "
           "got {}",
           n, names, py::str(py::type::of(w).attr("__name__")).cast<std::string>());
    if (array_.ndim() != 1 || array_.size() != n)
      Fail({"", 0, "weights"}, "expected an array of {} numbers ({}), got shape {}", n, names,
           py::repr(py::tuple(py::cast(
                        std::vector<py::ssize_t>(array_.shape(), array_.shape() + array_.ndim()))))
               .cast<std::string>());
    for (py::ssize_t i = 0; i < n; ++i)
      if (!std::isfinite(array_.data()[i]))
        Fail({"", 0, "weights"}, "{}: {} is not finite (weights must be finite)",
             t.variable_names()[static_cast<std::size_t>(i)], array_.data()[i]);
    view_ = true;
  }
  Eigen::Map<const Vec> x() const {
    if (view_) return {array_.data(), array_.size()};
    return {owned_.data(), owned_.size()};
  }

 private:
  bool view_ = false;  // x is array_ (else owned_)
  Array array_;
  Vec owned_;
};

py::list Strings(const std::vector<std::string>& v) {
  py::list out;
  for (const auto& s : v) out.append(s);
  return out;
}

// The roll-out log as numpy arrays (taking over the log's matrices), rows = recorded ticks.
py::dict LogDict(task::LiftBoxLog&& log) {
  sim::RolloutLog& r = log.rollout;
  const Eigen::Index n = r.steps;
  py::dict d;
  d["control_period"] = r.control_period;
  d["physics_dt"] = r.physics_dt;
  d["joint_names"] = Strings(r.joint_names);
  d["channels"] = Strings(log.channels);
  d["tau_max"] = Owned(std::move(r.tau_max));
  d["time"] = Owned(std::move(r.time), n);
  d["qpos"] = Owned(std::move(r.qpos), n);
  d["qvel"] = Owned(std::move(r.qvel), n);
  d["q"] = Owned(std::move(r.q_joint), n);
  d["q_target"] = Owned(std::move(r.q_target), n);
  d["tau"] = Owned(std::move(r.tau), n);
  d["tau_limit"] = Owned(std::move(r.tau_limit), n);
  d["qp_status"] = Owned(std::move(r.qp_status), n);
  d["reference"] = Owned(std::move(log.reference), n);
  d["achieved"] = Owned(std::move(log.achieved), n);
  d["p_lhand"] = Owned(std::move(log.p_lhand), n);
  d["p_rhand"] = Owned(std::move(log.p_rhand), n);
  d["p_waist"] = Owned(std::move(log.p_waist), n);
  d["p_box"] = Owned(std::move(log.p_box), n);
  d["com"] = Owned(std::move(log.com), n);
  d["com_outside"] = Owned(std::move(log.com_outside), n);
  d["overshoot"] = Owned(std::move(log.overshoot), n);
  d["air_time"] = Owned(std::move(log.air_time), n);
  d["waist_tilt"] = Owned(std::move(log.waist_tilt), n);
  d["contact"] = Owned(std::move(log.contact), n);
  d["payload"] = Owned(std::move(log.payload), n);
  return d;
}

py::dict EvaluationDict(const LiftBox& b, const task::Evaluation& e, const Vec& x) {
  const task::LiftBoxTask& t = *b.task;
  py::dict d;
  d["set"] = b.set;
  d["F"] = e.cost;
  d["margins"] = Owned(Vec(e.margins));
  d["margin_names"] = Strings(e.margin_names);
  py::dict by_name;
  for (std::size_t i = 0; i < e.margin_names.size(); ++i)
    by_name[py::str(e.margin_names[i])] = e.margins[static_cast<Eigen::Index>(i)];
  d["margin"] = by_name;
  d["feasible"] = e.feasible;
  d["reason"] = e.reason;
  d["outcome"] = sim::OutcomeName(e.outcome);
  d["steps"] = e.steps;
  d["planned_steps"] = e.planned_steps;
  d["grasp_step"] = e.grasp_step;
  d["sim_seconds"] = e.sim_seconds;
  d["wall_seconds"] = e.wall_seconds;
  d["x"] = Owned(Vec(x));
  py::list outside;
  for (int i = 0; i < t.dimension(); ++i)
    if (!(x[i] >= t.lower()[i] && x[i] <= t.upper()[i]))
      outside.append(t.variable_names()[static_cast<std::size_t>(i)]);
  d["weights_outside_bounds"] = outside;
  return d;
}

py::dict Evaluate(const LiftBox& b, const py::object& w, bool with_log, bool early_stop) {
  const WeightsArg arg(*b.task, b.set, w);
  const Eigen::Map<const Vec> x = arg.x();
  task::Evaluation e;
  task::LiftBoxLog log;
  {
    py::gil_scoped_release release;
    e = b.task->Evaluate(b.set, x, with_log ? &log : nullptr,
                         early_stop ? task::EarlyStop::kWhenInfeasible : task::EarlyStop::kOff);
  }
  py::dict d = EvaluationDict(b, e, Vec(x));
  if (with_log) d["log"] = LogDict(std::move(log));
  return d;
}

constexpr const char* kLiftBoxDoc = R"doc(The lift-box task of one initial set (paper Section IV):
the robot squats, grasps a 1 kg box on the floor in front and stands up with it, tracking the
set's ProMP means with the whole-body QP controller in MuJoCo. What `wbmo rollout` evaluates.

LiftBox(config, set='r_all')
  config: the experiment config (configs/lift_box.yaml; paths in it are relative to it).
  set: an initial set of Table I: r1..r4, r_all, s1..s5, s_all, all (see .sets).
  Loading retargets the manifest's demonstrations and fits the sets' ProMPs (0.1-1 s).
  Raises wbmo.Error naming the file and key of a bad config, or listing the sets.

The optimization vector x (Eq. 14, .variable_names): the 5 ProMP mean weights of waist_z
(m, bounds [0, 1]) then the 5 of com_x (m, bounds [-0.5, 0.5]); they replace the set's
waist-Z and CoM-X mean weights, the hands follow the set's means.

evaluate(w=None, log=True) -> dict, one roll-out (about 0.25 s; the GIL is released, so
threads evaluate in parallel; thread-safe):
  F                 cost of Eq. 13: the sum over the control ticks of the mean over the joints
                    of (v_i tau_i / tau_i^max)^2 (dimensionless; tau_i actuator plus joint-limit
                    torque, N m; a fall pads the missing ticks at the torque limits)
  margins           constraint values g (.margin_names order: front, back, left, right, height,
                    contact, grasp, return, qp), m or s; g <= 0 is satisfied
  margin            {name: value} of the same
  feasible          every margin <= 0
  reason            '' when feasible, else why not (the CLI's text)
  outcome           'completed', 'fell', 'qp_failed', 'sim_unstable' or 'stopped'
                    (early_stop=True: ended once a standing margin was > 0, the verdict
                    infeasible being certain; what the CMA-ES asks for its offspring)
  steps, planned_steps, grasp_step  control ticks (200 Hz) simulated, planned, of the grasp
  sim_seconds, wall_seconds
  x                 the evaluated weights; weights_outside_bounds: their names outside Eq. 14
  log               (log=True) per-tick numpy arrays, rows = steps: time (s), q, q_target (rad,
                    joints in log['joint_names'] order), tau, tau_limit (N m), qpos, qvel,
                    qp_status, reference and achieved (log['channels'], e.g. 'Waist.z', m),
                    p_lhand, p_rhand, p_waist, p_box, com (steps x 3, m, world frame),
                    com_outside (m), overshoot (front, back, left, right, m), air_time (s),
                    waist_tilt (rad), contact, payload; tau_max (N m), control_period,
                    physics_dt (s)
  w: None (the set's start, its ProMP mean weights: `wbmo rollout --set S`), an array of 10
  numbers (used in place when it is contiguous float64), a {variable name: value} dict, or the
  path of a weights JSON file (`--weights w.json`). Equal to the CLI's F and margins bit for
  bit. Raises wbmo.Error for a wrong count, an unknown name or a non-finite weight.

As an optimization problem (wbmo.optimize, scipy): minimize F(x) subject to margins(x) <= 0
and lower <= x <= upper, from .start.)doc";

}  // namespace

void BindLiftBox(py::module_& m) {
  py::class_<LiftBox>(m, "LiftBox", kLiftBoxDoc)
      .def(py::init([](const py::object& config, const std::string& set) {
             const std::string file = PathArg(config);
             LiftBox b;
             {
               py::gil_scoped_release release;
               b.task = task::LiftBoxTask::Load(file);
             }
             b.set = b.task->Set(set).name;  // throws listing the sets
             return b;
           }),
           py::arg("config"), py::arg("set") = "r_all")
      .def(
          "with_set",
          [](const LiftBox& b, const std::string& set) {
            return LiftBox{b.task, b.task->Set(set).name};
          },
          py::arg("set"), "the same loaded task for another initial set (nothing is reloaded)")
      .def("evaluate", &Evaluate, py::arg("w") = py::none(), py::arg("log") = true,
           py::arg("early_stop") = false,
           "One roll-out with weights w: a dict with F, margins, feasible, reason, log (see "
           "help(wbmo.LiftBox)).")
      .def(
          "read_weights",
          [](const LiftBox& b, const py::object& path) {
            const std::string file = PathArg(path);
            return ReadNamedValues(LoadJsonFile(file), b.task->variable_names(), file);
          },
          py::arg("path"),
          "x from a weights JSON file as `wbmo rollout --weights` reads it (an array, {\"x\": "
          "[...]} or {name: value}; the same errors)")
      .def_readonly("set", &LiftBox::set, "the initial set")
      .def_property_readonly(
          "sets", [](const LiftBox& b) { return b.task->SetNames(); },
          "every initial set of the config (Table I)")
      .def_property_readonly(
          "config", [](const LiftBox& b) { return b.task->config().file.string(); },
          "the config file")
      .def_property_readonly(
          "dimension", [](const LiftBox& b) { return b.task->dimension(); }, "n = 10 weights")
      .def_property_readonly(
          "variable_names", [](const LiftBox& b) { return b.task->variable_names(); },
          "'waist_z[0]' .. 'com_x[4]'")
      .def_property_readonly(
          "margin_names", [](const LiftBox& b) { return b.task->margin_names(); },
          "the constraints g, in order")
      .def_property_readonly(
          "lower", [](const LiftBox& b) { return b.task->lower(); },
          "lower bounds of x (Eq. 14), m")
      .def_property_readonly(
          "upper", [](const LiftBox& b) { return b.task->upper(); },
          "upper bounds of x (Eq. 14), m")
      .def_property_readonly(
          "x0", [](const LiftBox& b) { return b.task->StartPoint(b.set); },
          "the set's ProMP mean weights of x (what evaluate() rolls out "
          "without w), not clipped")
      .def_property_readonly(
          "start", [](const LiftBox& b) { return bench::LiftBoxStartPoint(*b.task, b.set); },
          "x0 clipped to the bounds: the start point of `wbmo optimize` and wbmo.optimize")
      .def_property_readonly(
          "promp", [](const LiftBox& b) { return b.task->Set(b.set).promp; },
          "the set's ProMP (a copy), duration = the roll-out's")
      .def_property_readonly(
          "robot",
          [](const LiftBox& b) {
            return std::const_pointer_cast<robot::RobotModel>(b.task->model_ptr());
          },
          "the task's wbmo.Robot")
      .def("__repr__", [](const LiftBox& b) {
        return fmt::format("<wbmo.LiftBox {} set {}: {} weights, {} margins>",
                           b.task->config().file.string(), b.set, b.task->dimension(),
                           b.task->margin_names().size());
      });
}

}  // namespace wbmo::python
