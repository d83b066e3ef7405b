#include "wbmo/control/tasks/com_task.h"

namespace wbmo::control {
namespace {

int CountAxes(const std::array<bool, 3>& axes) { return axes[0] + axes[1] + axes[2]; }
const char* kAxisNames[3] = {"x", "y", "z"};

}  // namespace

ComTask::ComTask(std::string name, const robot::RobotModel& model, const std::array<bool, 3>& axes,
                 double gain)
    : Task(std::move(name), CountAxes(axes), gain), J3_(3, model.nv()), Jframe_(6, model.nv()) {
  int row = 0;
  for (int a = 0; a < 3; ++a) {
    if (!axes[a]) continue;
    axis_of_row_[row++] = a;
    row_names_.emplace_back(kAxisNames[a]);
  }
  J3_.setZero();
  Jframe_.setZero();
}

void ComTask::SetCarriedLoad(double mass, int frame_a, int frame_b) {
  load_mass_ = mass > 0.0 ? mass : 0.0;
  load_frame_[0] = frame_a;
  load_frame_[1] = frame_b;
}

Vec3 ComTask::Value(const robot::RobotModel& model, const robot::RobotData& data) const {
  if (load_mass_ <= 0.0) return robot::CenterOfMass(model, data);
  const double* x = data.mj()->site_xpos;
  const Vec3 mid = 0.5 * (Vec3(x + 3 * load_frame_[0]) + Vec3(x + 3 * load_frame_[1]));
  return robot::CenterOfMassWithLoad(model, data, load_mass_, mid);
}

void ComTask::Compute(const robot::RobotModel& model, robot::RobotData* data, Eigen::Ref<Vec> e,
                      Eigen::Ref<MatRM> J) {
  const Vec3 c = Value(model, *data);
  robot::ComJacobian(model, data, J3_);
  if (load_mass_ > 0.0) {
    const double M = model.Mass(), m = load_mass_;
    J3_ *= M / (M + m);
    for (int f : load_frame_) {
      robot::FrameJacobian(model, data, f, Jframe_);
      J3_ += (0.5 * m / (M + m)) * Jframe_.topRows<3>();
    }
  }
  for (int r = 0; r < dim(); ++r) {
    const int a = axis_of_row_[r];
    e[r] = c_ref_[a] - c[a];
    J.row(r) = J3_.row(a);
  }
}

void ComTask::HoldCurrent(const robot::RobotModel& model, const robot::RobotData& data) {
  c_ref_ = Value(model, data);
  mutable_feedforward().setZero();
}

void ComTask::SetReference(const Vec3& c_W, const Vec3& v_W) {
  c_ref_ = c_W;
  for (int r = 0; r < dim(); ++r) mutable_feedforward()[r] = v_W[axis_of_row_[r]];
}

}  // namespace wbmo::control
