// Arguments shared by the mocap and retarget bindings: skeleton roles and lift options.
#pragma once

#include <optional>

#include <pybind11/pybind11.h>

#include "wbmo/mocap/lift.h"
#include "wbmo/mocap/skeleton.h"

namespace wbmo::python {

// roles: None (the detected skeleton's defaults) or the path of a roles YAML file.
mocap::SkeletonRoles RolesOf(const mocap::Recording& rec, const pybind11::object& roles);
// The default lift options with an optional step limit (m).
mocap::LiftOptions LiftOptionsOf(std::optional<double> max_foot_motion);

}  // namespace wbmo::python
