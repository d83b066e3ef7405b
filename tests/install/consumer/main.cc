// Loads a robot through the installed wbmo libraries and prints its mass.
#include <cstdio>

#include "wbmo/robot/robot_model.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto model = wbmo::robot::RobotModel::Load(argv[1]);
  std::printf("%s mass %.3f kg\n", model.name().c_str(), model.Mass());
  return 0;
}
