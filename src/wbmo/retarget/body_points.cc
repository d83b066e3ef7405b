#include "wbmo/retarget/body_points.h"

#include <string>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::retarget {

const std::vector<BodyPoint>& BodyPoints() {
  static const std::vector<BodyPoint> points = {
      {"waist", "pelvis", "waist", "Waist", true},
      {"com", nullptr, nullptr, "CoM", true},
      {"lhand", "left_hand", "left_hand", "LeftHand", true},
      {"rhand", "right_hand", "right_hand", "RightHand", true},
      {"lfoot", nullptr, "left_foot", "LeftFoot", false},
      {"rfoot", nullptr, "right_foot", "RightFoot", false},
      {"head", "head", "head", "Head", false},
  };
  return points;
}

const BodyPoint& FindBodyPoint(std::string_view name) {
  std::string names;
  for (const BodyPoint& p : BodyPoints()) {
    if (name == p.name) return p;
    names += names.empty() ? p.name : fmt::format(", {}", p.name);
  }
  throw Error(fmt::format("unknown body point '{}' (points: {})", name, names));
}

}  // namespace wbmo::retarget
