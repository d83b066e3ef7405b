// `import wbmo`: the module, its exception and its version; the stages are bound in
// python/<stage>_bindings.cc (bindings.h).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "wbmo/bench/build_info.h"
#include "wbmo/common/error.h"

namespace wbmo::python {

std::string PathArg(const py::handle& obj) {
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

}  // namespace wbmo::python

PYBIND11_MODULE(wbmo, m) {
  namespace py = pybind11;
  using namespace wbmo::python;
  m.doc() = R"doc(wbmo: whole-body movement optimization for humanoids from retargeted human motions
(Gomes et al., Humanoids 2019), the C++ library's pipeline from Python.

Stages, in pipeline order (each a thin binding of the library the `wbmo` CLI runs, so the
numbers are the CLI's to the last bit):
  read_recording, detect_lifts, lift_windows   motion capture (BVH, Xsens MVNX), lift windows
  Robot.load                                   the robot model (robot.yaml + MJCF/URDF)
  retarget, retarget_manifest                  Eq. 10 -> Demonstration (3 x N per body point)
  ProMP.fit / .mean / .sample / .condition     ProMPs (Eqs. 5-9); Rng, ViaPoint
  LiftBox(config, set).evaluate(w)             one MuJoCo roll-out: F (Eq. 13), margins, log
  optimize(problem, algorithm, budget, seed)   COBYLA / AGS (NLopt), constrained (1+1)-CMA-ES

Units: m, s, rad, N m, kg. Arrays are numpy float64; positions over time are 3 x N.
Errors in the inputs raise wbmo.Error (a RuntimeError) with the message the CLI prints after
"wbmo: error: ".)doc";

  py::register_exception<wbmo::Error>(m, "Error", PyExc_RuntimeError);
  m.attr("Error").attr("__doc__") =
      "An input wbmo rejects (a file, line, key or argument and what was expected). The message "
      "is the one the CLI prints after 'wbmo: error: '.";

  const nlohmann::json info = wbmo::bench::BuildInfo();
  m.attr("__version__") = info.at("wbmo").get<std::string>();
  py::dict build;
  for (auto it = info.begin(); it != info.end(); ++it) {
    if (it->is_boolean())
      build[py::str(it.key())] = it->get<bool>();
    else
      build[py::str(it.key())] = it->get<std::string>();
  }
  m.attr("build_info") = build;

  BindMocap(m);
  BindRobot(m);
  BindRetarget(m);
  BindPromp(m);
  BindLiftBox(m);
  BindOptim(m);
}
