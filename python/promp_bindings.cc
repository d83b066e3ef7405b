// ProMPs (Eqs. 5-9): wbmo.Rng, wbmo.ViaPoint, wbmo.ProMP (src/wbmo/promp/, common/rng.h).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "wbmo/common/error.h"
#include "wbmo/common/rng.h"
#include "wbmo/common/table.h"
#include "wbmo/promp/promp.h"
#include "wbmo/promp/promp_io.h"
#include "wbmo/retarget/demonstration.h"

namespace wbmo::python {

using promp::ProMP;

namespace {

// A via-point by trajectory name (promp::ViaPoint holds the index).
struct NamedViaPoint {
  double z = 0.0;
  std::string trajectory;
  double value = 0.0;
  double variance = 1e-6;
  int derivative = 0;
};

// rng: an int seed (a fresh wbmo.Rng) or a wbmo.Rng, whose stream continues.
template <typename F>
auto WithRng(const py::object& rng, F&& f) {
  if (py::isinstance<Rng>(rng)) return f(rng.cast<Rng&>());
  Rng local(rng.cast<std::uint64_t>());
  return f(local);
}

// The phases argument: a float (-> one phase) or an array of phases in [0, 1].
Vec PhasesOf(const py::object& z) {
  if (py::isinstance<py::float_>(z) || py::isinstance<py::int_>(z))
    return Vec::Constant(1, z.cast<double>());
  return z.cast<Vec>();
}

// One demonstration's table for the ProMP stage: a wbmo.Demonstration (its CSV form, as
// `wbmo retarget --out` writes it) or a CSV path (as `wbmo promp fit` reads it).
Table TableOf(const py::handle& demo) {
  if (py::isinstance<retarget::Demonstration>(demo))
    return retarget::ToTable(demo.cast<const retarget::Demonstration&>());
  return ReadCsv(PathArg(demo));
}

ProMP Fit(const py::sequence& demos, int n_basis, std::optional<std::vector<std::string>> names,
          double width, double ridge_lambda, double prior_variance) {
  if (demos.size() == 0) Fail({"", 0, "demonstrations"}, "no demonstration given");
  std::vector<Table> tables;
  for (const auto& d : demos) tables.push_back(TableOf(d));
  promp::DemonstrationSet set;
  set.names = names && !names->empty() ? *names : promp::SharedTrajectories(tables);
  if (set.names.empty())
    Fail({tables.front().source, 0, ""},
         "the demonstrations share no trajectory column (besides phase/time)");
  for (const auto& t : tables) set.demos.push_back(promp::ToDemonstration(t, set.names));
  promp::FitOptions fit;
  fit.n_bf = n_basis;
  fit.width = width;
  fit.ridge_lambda = ridge_lambda;
  fit.prior_variance = prior_variance;
  py::gil_scoped_release release;
  return ProMP::Fit(set.names, set.demos, fit);
}

std::vector<promp::ViaPoint> ViaPointsOf(const ProMP& p, const py::object& via) {
  std::vector<promp::ViaPoint> out;
  auto add = [&](const py::handle& item) {
    if (py::isinstance<py::str>(item)) {
      std::vector<promp::ViaPoint> v;
      try {
        v = promp::ParseViaPoints(item.cast<std::string>(), p);
      } catch (const Error& e) {
        throw Error(std::string("--at: ") + e.what());  // the message of `wbmo promp condition`
      }
      out.insert(out.end(), v.begin(), v.end());
      return;
    }
    const auto& n = item.cast<const NamedViaPoint&>();
    out.push_back({n.z, p.TrajectoryIndex(n.trajectory), n.value, n.variance, n.derivative});
  };
  if (py::isinstance<py::str>(via) || py::isinstance<NamedViaPoint>(via))
    add(via);
  else
    for (const auto& item : via.cast<py::sequence>()) add(item);
  return out;
}

void BindRng(py::module_& m) {
  py::class_<Rng>(m, "Rng", R"doc(wbmo's seeded random numbers (a 64-bit Mersenne Twister with its
own uniforms and normals): the same seed gives the numbers the CLI and the optimizers draw.
Pass one Rng to several calls to continue its stream; pass an int seed for a fresh one.)doc")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def_property_readonly("seed", &Rng::seed, "the seed it was made with")
      .def("uniform", py::overload_cast<>(&Rng::Uniform), "uniform in [0, 1)")
      .def("normal", &Rng::Normal, "standard normal N(0, 1)")
      .def("__repr__", [](const Rng& r) { return fmt::format("<wbmo.Rng seed {}>", r.seed()); });
}

void BindViaPoint(py::module_& m) {
  py::class_<NamedViaPoint>(m, "ViaPoint", R"doc(A Gaussian observation to condition a ProMP on:
trajectory `trajectory` at phase z has position `value` (derivative 0, in the trajectory's
units, m) or velocity dy/dt = `value` (derivative 1, units/s), with variance `variance`.
The same as one item of the CLI's --at 'z=0.5,lhand_z=0.25,var=1e-6'.)doc")
      .def(py::init(
               [](double z, std::string trajectory, double value, double variance, int derivative) {
                 return NamedViaPoint{z, std::move(trajectory), value, variance, derivative};
               }),
           py::arg("z"), py::arg("trajectory"), py::arg("value"), py::arg("variance") = 1e-6,
           py::arg("derivative") = 0)
      .def_readwrite("z", &NamedViaPoint::z, "phase in [0, 1]")
      .def_readwrite("trajectory", &NamedViaPoint::trajectory, "trajectory name")
      .def_readwrite("value", &NamedViaPoint::value, "position (m) or velocity (m/s)")
      .def_readwrite("variance", &NamedViaPoint::variance, ">= 0")
      .def_readwrite("derivative", &NamedViaPoint::derivative, "0 position, 1 velocity")
      .def("__repr__", [](const NamedViaPoint& v) {
        return fmt::format("<wbmo.ViaPoint z={} {}{}={} var={}>", v.z, v.trajectory,
                           v.derivative ? ".vel" : "", v.value, v.variance);
      });
}

}  // namespace

void BindPromp(py::module_& m) {
  BindRng(m);
  BindViaPoint(m);

  py::class_<ProMP>(m, "ProMP", R"doc(A Probabilistic Movement Primitive over D named 1-D
trajectories (Eqs. 5-9): y_d(z) = phi(z)^T w_d + eps, w ~ N(mu_w, Sigma_w), n normalized
Gaussian basis functions of the phase z in [0, 1] (Eqs. 7-8), duration T in s (z = t / T).

Weights are trajectory-major: K = D n entries, w = [w_0; w_1; ...]. Trajectory values are
in the demonstrations' units (m). Arrays returned: rows = phases, columns = trajectories.)doc")
      .def(
          py::init([](std::vector<std::string> names, const Vec& mean, const Mat& covariance,
                      const Vec& sigma_y, int n_basis, double width, double duration, int n_demos) {
            return ProMP(promp::Basis(n_basis, width), std::move(names), mean, covariance, sigma_y,
                         duration, n_demos);
          }),
          py::arg("names"), py::arg("mean"), py::arg("covariance"), py::arg("sigma_y"),
          py::kw_only(), py::arg("n_basis") = 5, py::arg("width") = 0.0, py::arg("duration") = 1.0,
          py::arg("n_demos") = 0,
          "A ProMP from its parts: names (D), mu_w (K), Sigma_w (K x K), sigma_y (D variances); "
          "width 0 = the default overlap. Raises wbmo.Error for inconsistent sizes.")
      .def_static(
          "fit", &Fit, py::arg("demos"), py::kw_only(), py::arg("n_basis") = 5,
          py::arg("trajectories") = py::none(), py::arg("width") = 0.0,
          py::arg("ridge_lambda") = promp::FitOptions{}.ridge_lambda,
          py::arg("prior_variance") = promp::FitOptions{}.prior_variance,
          R"doc(Fits one ProMP to demonstrations (ridge regression per demonstration, then the
mean and covariance with the prior), as `wbmo promp fit DEMOS --nbf N` does (the same bits).

Args:
  demos: list of wbmo.Demonstration and/or demonstration CSV paths.
  n_basis: basis functions per trajectory (the paper: 5).
  trajectories: the columns to fit, e.g. ['waist_z', 'com_x']; None = every column the
    demonstrations share (as the CLI without --trajectories).
  width: basis width h (Eq. 7); 0 = neighbours cross at half maximum.
  ridge_lambda, prior_variance: --lambda and --prior-var of the CLI.)doc")
      .def_static(
          "load", [](const py::object& path) { return promp::LoadProMP(PathArg(path)); },
          py::arg("path"), "reads a ProMP JSON file (wbmo.Error naming the file and key)")
      .def(
          "save",
          [](const ProMP& p, const py::object& path) { promp::SaveProMP(PathArg(path), p); },
          py::arg("path"), "writes the JSON file `wbmo promp fit --out` writes (exact round trip)")
      .def(
          "to_json", [](const ProMP& p) { return promp::ToJson(p).dump(); },
          "the JSON text of save()")
      .def_property_readonly("names", &ProMP::names, "trajectory names (D), in weight order")
      .def_property_readonly("n_basis", &ProMP::num_basis, "basis functions per trajectory n")
      .def_property_readonly(
          "width", [](const ProMP& p) { return p.basis().width(); }, "basis width h (Eq. 7)")
      .def_property_readonly(
          "centres", [](const ProMP& p) { return p.basis().Centres(); }, "basis centres (n,)")
      .def_property_readonly("num_weights", &ProMP::num_weights, "K = D n")
      .def_property_readonly("duration", &ProMP::duration, "T, s")
      .def_property_readonly("num_demos", &ProMP::num_demos, "demonstrations fitted")
      .def_property_readonly(
          "mean_weights",
          [](py::object self) { return View(self.cast<const ProMP&>().mean(), self); },
          "mu_w (K,), a read-only view")
      .def_property_readonly(
          "weight_covariance",
          [](py::object self) { return View(self.cast<const ProMP&>().covariance(), self); },
          "Sigma_w (K x K), a read-only view")
      .def_property_readonly(
          "sigma_y",
          [](py::object self) { return View(self.cast<const ProMP&>().sigma_y(), self); },
          "observation-noise variances (D,)")
      .def(
          "weights", [](const ProMP& p, const std::string& name) { return Vec(p.weights(name)); },
          py::arg("name"), "the n mean weights of one trajectory")
      .def(
          "mean",
          [](const ProMP& p, const py::object& z) -> py::array {
            Mat y = p.MeanTrajectory(PhasesOf(z));
            if (!py::isinstance<py::float_>(z) && !py::isinstance<py::int_>(z))
              return Owned(std::move(y));
            return Owned(Vec(y.row(0).transpose()));
          },
          py::arg("z"),
          "mean trajectory phi(z)^T mu_w (Eq. 5): (D,) for one phase, (len(z), D) for an array")
      .def(
          "trajectory",
          [](const ProMP& p, const Vec& z, const Vec& w, int derivative) {
            return p.Trajectory(z, w, derivative);
          },
          py::arg("z"), py::arg("w"), py::arg("derivative") = 0,
          "trajectory of a weight vector w (K,) at phases z: (len(z), D); derivative 0, 1, 2 "
          "w.r.t. z")
      .def(
          "variance", [](const ProMP& p, const Vec& z) { return p.Variance(z); }, py::arg("z"),
          "Eq. 9 marginal variances at phases z: (len(z), D), m^2")
      .def("covariance", &ProMP::Covariance, py::arg("z"),
           "Eq. 9 covariance of y(z) at one phase: (D, D), m^2")
      .def(
          "sample_weights",
          [](const ProMP& p, int n, const py::object& rng) {
            return WithRng(rng, [&](Rng& r) { return p.SampleWeights(n, r); });
          },
          py::arg("n") = 1, py::arg("rng") = 1,
          "n weight vectors from N(mu_w, Sigma_w): (n, K); rng: int seed or wbmo.Rng")
      .def(
          "sample",
          [](const ProMP& p, int n, const py::object& rng, int points) {
            if (n < 1 || points < 2)
              Fail({"", 0, "sample"}, "expected n >= 1 and points >= 2, got n {} points {}", n,
                   points);
            const Mat w = WithRng(rng, [&](Rng& r) { return p.SampleWeights(n, r); });
            const Vec z = Vec::LinSpaced(points, 0.0, 1.0);
            py::array_t<double> out({n, points, p.num_trajectories()});
            auto o = out.mutable_unchecked<3>();
            for (int s = 0; s < n; ++s) {
              const Mat y = p.Trajectory(z, w.row(s).transpose());
              for (int k = 0; k < points; ++k)
                for (int d = 0; d < p.num_trajectories(); ++d) o(s, k, d) = y(k, d);
            }
            return out;
          },
          py::arg("n") = 1, py::arg("rng") = 1, py::arg("points") = 101,
          R"doc(n sampled trajectories at `points` phases z = linspace(0, 1, points): (n, points, D),
the values `wbmo promp sample PROMP --n N --seed SEED --points P` writes.
rng: int seed or wbmo.Rng.)doc")
      .def(
          "condition",
          [](const ProMP& p, const py::object& via) { return p.Condition(ViaPointsOf(p, via)); },
          py::arg("via"),
          R"doc(Gaussian conditioning on via-points (Paraschos et al. 2013): a new ProMP.

via: a wbmo.ViaPoint, a CLI spec 'z=0.5,lhand_z=0.25,var=1e-6' (`wbmo promp condition --at`;
'name.vel' for a velocity), or a list of either.)doc")
      .def("with_duration", &ProMP::WithDuration, py::arg("seconds"),
           "the same y(z) over another duration (time modulation)")
      .def("marginal", &ProMP::Marginal, py::arg("names"),
           "the joint marginal of a subset of trajectories (in the given order)")
      .def("log_likelihood", &ProMP::LogLikelihood, py::arg("z"), py::arg("Y"),
           "log-density of an observed trajectory Y (len(z), D), the weights integrated out")
      .def("__repr__", [](const ProMP& p) {
        return fmt::format("<wbmo.ProMP {} trajectories ({}), n_basis {}, T {:g} s, {} demos>",
                           p.num_trajectories(), fmt::join(p.names(), ", "), p.num_basis(),
                           p.duration(), p.num_demos());
      });
}

}  // namespace wbmo::python
