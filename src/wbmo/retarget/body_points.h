// The body points of the whole pipeline, in one table. The same point has a name in each
// stage: the human skeleton's role (mocap), the demonstration's and the ProMP's trajectory
// columns (retarget, promp), the robot's frame role (robot.yaml), the controller task the
// shipped configs give it, and the log columns of a roll-out (task). This table is the one
// place that says which is which:
//
//   point   human role   robot frame   controller task   columns            retargeted (Eq. 10)
//   waist   pelvis       waist         Waist             waist_x..z         yes (chains: waist)
//   com     (the CoM)    (the CoM)     CoM               com_x..z           yes (chains: com)
//   lhand   left_hand    left_hand     LeftHand          lhand_x..z         yes (chains: hands)
//   rhand   right_hand   right_hand    RightHand         rhand_x..z         yes (chains: hands)
//   lfoot   -            left_foot     LeftFoot          -                  no (held)
//   rfoot   -            right_foot    RightFoot         -                  no (held)
//   head    head         head          Head              -                  no (held)
//
// A trajectory (experiment config `trajectories:`) names a column, e.g. waist_z, and the
// controller task axes it drives, e.g. Waist.z; the controller tasks are config data, so
// `task` is the shipped configs' name, used in messages and documentation.
#pragma once

#include <string_view>
#include <vector>

namespace wbmo::retarget {

struct BodyPoint {
  const char* name;         // columns "<name>_x|y|z" (demonstrations, logs); retargeting key
  const char* human_role;   // mocap::SkeletonRoles key; nullptr: the CoM, or not retargeted
  const char* robot_frame;  // robot.yaml frame role; nullptr: the robot's CoM
  const char* task;         // controller task of the shipped configs
  bool retargeted;          // Eq. 10 gives it a trajectory
};

// Every point, in the table's order (the retargeted ones first).
const std::vector<BodyPoint>& BodyPoints();
// The point named `name` (throws wbmo::Error listing the names).
const BodyPoint& FindBodyPoint(std::string_view name);

}  // namespace wbmo::retarget
