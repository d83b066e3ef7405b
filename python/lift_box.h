// wbmo.LiftBox: the lift-box task of one initial set (shared by the lift-box and optimizer
// bindings).
#pragma once

#include <memory>
#include <string>

#include "wbmo/task/lift_box.h"

namespace wbmo::python {

struct LiftBox {
  std::shared_ptr<const task::LiftBoxTask> task;  // immutable, shared by every copy and thread
  std::string set;                                // an initial set of the task (Table I)
};

}  // namespace wbmo::python
