// The optimizers: wbmo.optimize, wbmo.TestProblem (src/wbmo/optim/: Problem, Optimizer,
// RunOptimizer, ResultJson; src/wbmo/bench/lift_box_problem.h for the lift-box task).
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "lift_box.h"
#include "wbmo/bench/lift_box_problem.h"
#include "wbmo/common/error.h"
#include "wbmo/optim/run.h"
#include "wbmo/optim/test_problems.h"

namespace wbmo::python {

namespace {

// A Python exception raised inside a run (the problem's evaluate, Ctrl-C): kept, the run is
// stopped with a C++ exception (the optimizers report it as a failure), and raised again once
// the run returns.
struct PendingError {
  std::optional<py::error_already_set> error;

  // Stores the current Python exception and throws to stop the optimizer.
  [[noreturn]] void Stop(py::error_already_set&& e) {
    error.emplace(std::move(e));
    throw std::runtime_error("stopped by a Python exception");
  }
};

// A problem written in Python: an object with lower, upper (n numbers each), constraint_names
// (m names) or num_constraints, optionally variable_names and name, and evaluate(x) returning
// (f, g), or a dict with F and margins (LiftBox.evaluate's) or f and g.
class PyProblem : public optim::Problem {
 public:
  PyProblem(py::object problem, PendingError* pending)
      : problem_(std::move(problem)), pending_(pending) {
    auto value = [&](const char* name) {
      py::object v = problem_.attr(name);
      return PyCallable_Check(v.ptr()) ? v() : v;
    };
    lower_ = value("lower").cast<Vec>();
    upper_ = value("upper").cast<Vec>();
    if (py::hasattr(problem_, "constraint_names")) {
      constraints_ = value("constraint_names").cast<std::vector<std::string>>();
    } else if (py::hasattr(problem_, "num_constraints")) {
      const int m = value("num_constraints").cast<int>();
      for (int j = 0; j < m; ++j) constraints_.push_back(fmt::format("g{}", j));
    } else {
      Fail({"", 0, "problem"},
           "a Python problem needs constraint_names (a list of names) or num_constraints "
           "besides lower, upper and evaluate(x) -> (f, g)");
    }
    if (py::hasattr(problem_, "variable_names"))
      variables_ = value("variable_names").cast<std::vector<std::string>>();
    else
      variables_ = optim::Problem::variable_names();
    name_ = py::hasattr(problem_, "name") ? py::str(value("name")).cast<std::string>()
                                          : std::string("python");
    if (!py::hasattr(problem_, "evaluate"))
      Fail({"", 0, "problem"}, "a Python problem needs evaluate(x) -> (f, g)");
  }

  std::string name() const override { return name_; }
  Vec lower() const override { return lower_; }
  Vec upper() const override { return upper_; }
  std::vector<std::string> constraint_names() const override { return constraints_; }
  std::vector<std::string> variable_names() const override { return variables_; }

  optim::Evaluation Evaluate(const Vec& x) override {
    py::gil_scoped_acquire gil;
    try {
      const py::object r = problem_.attr("evaluate")(x);
      optim::Evaluation e;
      if (py::isinstance<py::dict>(r)) {
        const auto d = r.cast<py::dict>();
        const bool lift_box = d.contains("F");
        e.f = d[lift_box ? "F" : "f"].cast<double>();
        e.g = d[lift_box ? "margins" : "g"].cast<Vec>();
      } else {
        const auto t = r.cast<py::tuple>();
        if (t.size() != 2) throw py::value_error("evaluate(x) must return (f, g)");
        e.f = t[0].cast<double>();
        e.g = t[1].cast<Vec>();
      }
      return e;
    } catch (py::error_already_set& e) {
      pending_->Stop(std::move(e));
    } catch (const py::cast_error& e) {
      PyErr_SetString(PyExc_TypeError,
                      fmt::format("problem.evaluate(x): expected (f, g) or a dict with F and "
                                  "margins: {}",
                                  e.what())
                          .c_str());
      pending_->Stop(py::error_already_set());
    } catch (const py::builtin_exception& e) {
      e.set_error();
      pending_->Stop(py::error_already_set());
    }
  }

 private:
  py::object problem_;
  PendingError* pending_;
  Vec lower_, upper_;
  std::vector<std::string> constraints_, variables_;
  std::string name_;
};

// wbmo.TestProblem: a known constrained problem of optim/test_problems.h by name.
struct TestProblemHandle {
  std::string name;
  std::unique_ptr<optim::TestProblem> Make() const { return optim::MakeTestProblem(name); }
};

// What optimize() runs on, and its default start.
struct Choice {
  std::unique_ptr<optim::Problem> problem;
  Vec x0;
  std::string set;
};

Choice ChoiceOf(const py::object& problem, PendingError* pending) {
  Choice c;
  if (py::isinstance<LiftBox>(problem)) {
    const auto& b = problem.cast<const LiftBox&>();
    c.problem = std::make_unique<bench::LiftBoxProblem>(b.task, b.set);
    c.x0 = bench::LiftBoxStartPoint(*b.task, b.set);
    c.set = b.set;
  } else if (py::isinstance<TestProblemHandle>(problem)) {
    auto p = problem.cast<const TestProblemHandle&>().Make();
    c.x0 = p->x_feasible();
    c.set = "feasible_start";
    c.problem = std::move(p);
  } else {
    c.problem = std::make_unique<PyProblem>(problem, pending);
    if (py::hasattr(problem, "x0")) c.x0 = problem.attr("x0").cast<Vec>();
    c.set = "x0";
  }
  return c;
}

py::dict HistoryDict(const optim::History& h) {
  const auto k = static_cast<Eigen::Index>(h.entries.size());
  const Eigen::Index n = k ? h.entries[0].x.size() : 0;
  const Eigen::Index m = static_cast<Eigen::Index>(h.constraint_names.size());
  Vec f(k), best(k);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> feasible(k);
  MatRM x(k, n), g(k, m);
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto& e = h.entries[static_cast<std::size_t>(i)];
    f[i] = e.f;
    feasible[i] = e.feasible;
    best[i] = e.any_feasible ? e.best_feasible_f : std::nan("");
    x.row(i) = e.x.transpose();
    if (e.g.size() == m) g.row(i) = e.g.transpose();
  }
  py::dict d;
  d["f"] = Owned(std::move(f));
  d["feasible"] = Owned(std::move(feasible));
  d["best_feasible_f"] = Owned(std::move(best));
  d["x"] = Owned(std::move(x));
  d["g"] = Owned(std::move(g));
  return d;
}

py::dict Optimize(const py::object& problem, const std::string& algorithm, int budget,
                  std::uint64_t seed, const py::object& x0, std::optional<double> initial_step,
                  std::optional<double> sigma_tolerance, double feasibility_tolerance,
                  std::optional<double> xtol_rel, std::optional<double> ftol_rel,
                  std::optional<double> stop_value) {
  PendingError pending;
  Choice c = ChoiceOf(problem, &pending);
  optim::RunSpec spec;
  spec.algorithm = algorithm;
  spec.x0 = x0.is_none() ? c.x0 : x0.cast<Vec>();
  if (spec.x0.size() == 0) Fail({"", 0, "x0"}, "no start point: give x0 (or problem.x0)");
  spec.set = c.set;
  spec.options.budget = budget;
  spec.options.seed = seed;
  spec.options.initial_step = initial_step;
  if (sigma_tolerance) spec.options.sigma_tolerance = *sigma_tolerance;
  spec.options.feasibility_tolerance = feasibility_tolerance;
  spec.options.xtol_rel = xtol_rel;
  spec.options.ftol_rel = ftol_rel;
  spec.options.stop_value = stop_value;
  // Ctrl-C stops the run after the current evaluation.
  spec.options.on_evaluation = [&pending](const optim::HistoryEntry&, int) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) pending.Stop(py::error_already_set());
  };
  optim::RunRecord run;
  {
    py::gil_scoped_release release;
    run = optim::RunOptimizer(*c.problem, spec);
  }
  if (pending.error) throw *pending.error;
  if (run.result.status == optim::Status::kInvalidProblem) throw Error(run.result.reason);

  const nlohmann::json j = optim::ResultJson(*c.problem, spec, run);
  py::dict d = py::module_::import("json").attr("loads")(j.dump()).cast<py::dict>();
  d["best_x"] = Owned(Vec(run.result.best_x));
  d["x0"] = Owned(Vec(spec.x0));
  d["best_f"] = run.result.best_f;
  d["f_initial"] = run.result.f_initial;
  d["variable_names"] = c.problem->variable_names();
  d["constraint_names"] = c.problem->constraint_names();
  d["history"] = HistoryDict(run.history);
  return d;
}

}  // namespace

void BindOptim(py::module_& m) {
  py::class_<TestProblemHandle>(m, "TestProblem", R"doc(A constrained test problem with a known
optimum (src/wbmo/optim/test_problems.h), as `wbmo optimize --problem NAME` runs it:
g06, g07, g09, g10 (CEC 2006), sphere, quadratic, tr2, p240, p241, hb, ball2d, halfspace10d.)doc")
      .def(py::init([](const std::string& name) {
             (void)optim::MakeTestProblem(name);  // throws listing the names
             return TestProblemHandle{name};
           }),
           py::arg("name"))
      .def_readonly("name", &TestProblemHandle::name, "the problem's name")
      .def_property_readonly(
          "lower", [](const TestProblemHandle& p) { return p.Make()->lower(); },
          "lower bounds (n,)")
      .def_property_readonly(
          "upper", [](const TestProblemHandle& p) { return p.Make()->upper(); },
          "upper bounds (n,)")
      .def_property_readonly(
          "constraint_names",
          [](const TestProblemHandle& p) { return p.Make()->constraint_names(); },
          "one name per constraint g_j (g <= 0 is feasible)")
      .def_property_readonly(
          "f_opt", [](const TestProblemHandle& p) { return p.Make()->f_opt(); },
          "the known optimum")
      .def_property_readonly(
          "x_opt", [](const TestProblemHandle& p) { return p.Make()->x_opt(); },
          "a known minimizer")
      .def_property_readonly(
          "x0", [](const TestProblemHandle& p) { return p.Make()->x_feasible(); },
          "the documented feasible start (`--start feasible`)")
      .def_property_readonly(
          "x_infeasible", [](const TestProblemHandle& p) { return p.Make()->x_infeasible(); },
          "the documented infeasible start (empty for bound-only problems)")
      .def(
          "evaluate",
          [](const TestProblemHandle& p, const Vec& x) {
            const optim::Evaluation e = p.Make()->Evaluate(x);
            return std::make_pair(e.f, e.g);
          },
          py::arg("x"), "(f, g) at x; g <= 0 is feasible")
      .def("__repr__",
           [](const TestProblemHandle& p) { return fmt::format("<wbmo.TestProblem {}>", p.name); });
  m.def("test_problems", &optim::TestProblemNames, "the names wbmo.TestProblem accepts");
  m.def("algorithms", &optim::AlgorithmNames, "the names optimize() accepts");

  m.def("optimize", &Optimize, py::arg("problem"), py::arg("algorithm") = "cobyla",
        py::arg("budget") = 500, py::arg("seed") = 1, py::kw_only(), py::arg("x0") = py::none(),
        py::arg("initial_step") = py::none(), py::arg("sigma_tolerance") = py::none(),
        py::arg("feasibility_tolerance") = 0.0, py::arg("xtol_rel") = py::none(),
        py::arg("ftol_rel") = py::none(), py::arg("stop_value") = py::none(),
        R"doc(Minimizes f(x) subject to g(x) <= 0 and lower <= x <= upper with one of wbmo's
optimizers through optim::Optimizer, as `wbmo optimize` does (same ledger, same numbers).

Args:
  problem: a wbmo.LiftBox (one roll-out per evaluation, f = F, g = the margins; the C++ loop
    runs without the GIL), a wbmo.TestProblem, or any Python object with lower, upper,
    constraint_names (or num_constraints) and evaluate(x) -> (f, g) (or a dict with F and
    margins); optional x0, variable_names, name.
  algorithm: 'cobyla', 'ags' (NLopt), 'ccmaes' (our constrained (1+1)-CMA-ES), 'bo' (our
    constrained Bayesian optimization), 'isres', ...
  budget: K, the most evaluations (the start point is the first).
  seed: all randomness (CMA-ES draws, nlopt_srand).
  x0: start point; default the problem's (LiftBox.start, TestProblem.x0, problem.x0).
  initial_step: relative to the bound ranges (CMA-ES sigma_0, default 0.1; BO initial
    trust-region half-width, default 0.2; NLopt's initial step, default NLopt's own). sigma_tolerance, feasibility_tolerance, xtol_rel, ftol_rel,
    stop_value: the options of `wbmo optimize`.

Returns: a dict: the keys of `wbmo optimize --out`'s result.json (F_initial, F_star, I of
Eq. 18 = 1 - F_star / F_initial or None, feasible_start, feasible_end, status, reason,
evaluations, infeasible_evaluations, bound_rejections, best_weights, initial_weights,
best_margins, ...) and best_x, x0, best_f, f_initial (arrays/floats), variable_names,
constraint_names, history {f (K,), feasible (K,), best_feasible_f (K,, NaN before the first
feasible point), x (K, n), g (K, m)}.
Raises: wbmo.Error for an unknown algorithm or an invalid problem/start/options; the Python
exception of a Python problem's evaluate; KeyboardInterrupt on Ctrl-C (after the current
evaluation).)doc");
}

}  // namespace wbmo::python
