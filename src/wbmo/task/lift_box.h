// The lift-box task (paper Section IV-A), one concept per header in task/lift_box/:
//   config.h        the experiment's config (configs/lift_box.yaml) and its loader
//   initial_sets.h  Table I: the ProMPs of the retargeted demonstrations
//   simulation.h    inside a roll-out: the ProMP references, standing and grasp checks, box
//   payload.h       the grasp region (Eqs. 15-16) and the box's weight on the hands
//   log.h           what a roll-out of the task records
//   cost.h          F, Eq. 13
//   margins.h       the constraint margins, Eqs. 15-17 and standing
//   evaluator.h     Evaluate(set, x) -> Evaluation, what the optimizers call
//   physics_compare.h  other physics settings vs a reference: cost, deviations, verdicts
#pragma once

#include "wbmo/task/lift_box/config.h"
#include "wbmo/task/lift_box/cost.h"
#include "wbmo/task/lift_box/evaluator.h"
#include "wbmo/task/lift_box/initial_sets.h"
#include "wbmo/task/lift_box/log.h"
#include "wbmo/task/lift_box/margins.h"
#include "wbmo/task/lift_box/payload.h"
#include "wbmo/task/lift_box/physics_compare.h"
#include "wbmo/task/lift_box/simulation.h"
