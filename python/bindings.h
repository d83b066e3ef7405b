// The Python module `wbmo` (pybind11): one Bind* function per pipeline stage, each in its own
// file (python/<stage>_bindings.cc), called in pipeline order by wbmo_module.cc; and the array
// helpers they share.
//
// Arrays: numpy float64 in and out. Inputs arrive as Eigen::Ref / Eigen::Map of the caller's
// buffer when it is contiguous float64 (no copy); outputs either view memory of a C++ object
// that Python keeps alive (View) or take over a C++ matrix that is no longer needed (Owned).
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

namespace wbmo::python {

namespace py = pybind11;

void BindMocap(py::module_& m);
void BindRobot(py::module_& m);
void BindRetarget(py::module_& m);
void BindPromp(py::module_& m);
void BindLiftBox(py::module_& m);
void BindOptim(py::module_& m);

namespace detail {

template <typename M>
py::array MakeArray(const M& m, Eigen::Index rows, py::handle base) {
  using S = typename M::Scalar;
  const Eigen::Index r = rows < 0 ? m.rows() : rows;
  if constexpr (M::ColsAtCompileTime == 1) {
    return py::array(py::dtype::of<S>(), {r}, {static_cast<py::ssize_t>(sizeof(S))}, m.data(),
                     base);
  } else {
    return py::array(py::dtype::of<S>(), {r, m.cols()},
                     {static_cast<py::ssize_t>(m.rowStride() * sizeof(S)),
                      static_cast<py::ssize_t>(m.colStride() * sizeof(S))},
                     m.data(), base);
  }
}

}  // namespace detail

// A read-only numpy view of `m`, which lives inside the C++ object `owner` (a Python object
// that the array keeps alive). rows >= 0: only the first rows (e.g. the recorded ticks).
template <typename M>
py::array View(const M& m, py::handle owner, Eigen::Index rows = -1) {
  py::array a = detail::MakeArray(m, rows, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// A numpy array that takes over `m` (moved to the heap, freed with the array). rows >= 0: the
// array shows only the first rows.
template <typename M>
py::array Owned(M&& m, Eigen::Index rows = -1) {
  using T = std::decay_t<M>;
  static_assert(!std::is_lvalue_reference_v<M>, "Owned takes a matrix that is given up");
  auto* heap = new T(std::move(m));
  py::capsule owner(heap, [](void* p) { delete static_cast<T*>(p); });
  return detail::MakeArray(*heap, rows, owner);
}

// The argument as a C-contiguous float64 numpy array (no copy when it already is one).
inline py::array_t<double, py::array::c_style | py::array::forcecast> AsArray(
    const py::handle& obj) {
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
}

// A path argument: str or os.PathLike.
std::string PathArg(const py::handle& obj);

}  // namespace wbmo::python
