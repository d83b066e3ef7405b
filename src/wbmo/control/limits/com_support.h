// Optional limit: the centre of mass stays inside the support polygon.
//
// The polygon is the convex hull, in the floor plane, of the two sole rectangles
// (sole_length x sole_width, centred on the left_foot / right_foot sites, along the sites' x
// and y axes), each edge moved inwards by `margin`. With outward unit normal n_i and a point
// p_i of edge i, the CoM one control period T ahead must satisfy
//   n_i' (c_xy + T J_com,xy dq) <= n_i' p_i - margin,
// i.e. the QP rows  G_i dq <= h_i  with  G_i = T n_i' J_com,xy,  h_i = n_i' p_i - margin -
// n_i' c_xy  (m). Up to kMaxRows rows; unused rows are G = 0, h = +inf. A Limit
// (control/limits/limit.h) with rows only.
#pragma once

#include "wbmo/common/types.h"
#include "wbmo/control/limits/limit.h"
#include "wbmo/robot/robot_data.h"
#include "wbmo/robot/robot_model.h"

namespace wbmo::control {

struct ComSupportOptions {
  double margin = 0.01;       // m
  double sole_length = 0.16;  // m, along the sole site's x axis
  double sole_width = 0.07;   // m, along its y axis
};

class ComSupportLimit : public Limit {
 public:
  static constexpr int kMaxRows = 8;  // hull of 8 corners

  ComSupportLimit(const robot::RobotModel& model, const ComSupportOptions& options);

  int num_rows() const override { return kMaxRows; }
  // G (kMaxRows x nv) and h (kMaxRows) at the current kinematics of `data`.
  void ComputeRows(const robot::RobotModel& model, robot::RobotData* data, double T,
                   Eigen::Ref<Mat> G, Eigen::Ref<Vec> h) override;

  const ComSupportOptions& options() const { return options_; }

 private:
  ComSupportOptions options_;
  int left_ = -1, right_ = -1;
  MatRM J3_;
};

}  // namespace wbmo::control
