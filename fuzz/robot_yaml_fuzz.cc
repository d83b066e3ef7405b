// The robot description loader (robot::RobotModel::Load) on an arbitrary robot.yaml next to
// the shipped icub.xml (copied once into the fuzzer's folder).
#include "fuzz_target.h"
#include "wbmo/robot/robot_model.h"

WBMO_FUZZ_TARGET(robot_yaml) {
  const auto file = wbmo::fuzz::WriteInput(data, size, "robot.yaml");
  static const bool copied = [&] {
    std::filesystem::copy_file(std::string(WBMO_SOURCE_DIR) + "/models/icub/icub.xml",
                               file.parent_path() / "icub.xml",
                               std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  return wbmo::fuzz::AcceptOrReject([&] { (void)wbmo::robot::RobotModel::Load(file); });
}
