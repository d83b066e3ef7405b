// Centre-of-mass task: any subset of the world axes x, y, z of the whole-body CoM.
//
//   e = c_ref - p_W_com (m),   J = rows of J_W_com (robot::ComJacobian, 3 x nv)
//
// With a carried load (SetCarriedLoad: the grasped box, paper Section IV-A) the task controls
// the CoM of robot and load, the load a point mass m at the midpoint of two frames a, b:
//   c = (M c_robot + m (p_a + p_b) / 2) / (M + m),
//   J = (M J_com + m (J_a + J_b) / 2) / (M + m)   (J_a, J_b: linear rows of the frames).
#pragma once

#include <array>

#include "wbmo/control/task.h"

namespace wbmo::control {

class ComTask : public Task {
 public:
  ComTask(std::string name, const robot::RobotModel& model, const std::array<bool, 3>& axes,
          double gain);

  void Compute(const robot::RobotModel& model, robot::RobotData* data, Eigen::Ref<Vec> e,
               Eigen::Ref<MatRM> J) override;
  void HoldCurrent(const robot::RobotModel& model, const robot::RobotData& data) override;
  bool RowSettable(int) const override { return true; }

  void SetReference(const Vec3& c_W, const Vec3& v_W);
  // Load of `mass` kg carried at the midpoint of frames a and b (site ids); mass 0 removes
  // it. Takes effect at the next Compute / HoldCurrent.
  void SetCarriedLoad(double mass, int frame_a, int frame_b);
  double carried_mass() const { return load_mass_; }
  // The controlled point: the CoM of the robot and the carried load (kinematics current).
  Vec3 Value(const robot::RobotModel& model, const robot::RobotData& data) const;
  const Vec3& reference() const { return c_ref_; }

 protected:
  void SetRowValue(int row, double value) override { c_ref_[axis_of_row_[row]] = value; }

 private:
  std::array<int, 3> axis_of_row_{};
  Vec3 c_ref_ = Vec3::Zero();
  MatRM J3_;      // 3 x nv scratch
  MatRM Jframe_;  // 6 x nv scratch
  double load_mass_ = 0.0;
  int load_frame_[2] = {-1, -1};
};

}  // namespace wbmo::control
