#include "wbmo/robot/mujoco_messages.h"

#include <atomic>
#include <mutex>

#include "wbmo/common/error.h"

namespace wbmo::robot {
namespace {

std::atomic<std::uint64_t> warning_count{0};

std::mutex& LastWarningMutex() {
  static std::mutex mutex;
  return mutex;
}
std::string& LastWarning() {
  static std::string text;
  return text;
}

void OnMujocoError(const char* msg) { throw Error(std::string("MuJoCo error: ") + msg); }

void OnMujocoWarning(const char* msg) {
  {
    const std::lock_guard<std::mutex> lock(LastWarningMutex());
    LastWarning() = msg;
  }
  warning_count.fetch_add(1);
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

MujocoWarnings MujocoWarningsSoFar() {
  MujocoWarnings w;
  w.count = warning_count.load();
  const std::lock_guard<std::mutex> lock(LastWarningMutex());
  w.last = LastWarning();
  return w;
}

const char* MujocoWarningName(int i) {
  switch (i) {
    case mjWARN_INERTIA:
      return "inertia matrix too close to singular";
    case mjWARN_CONTACTFULL:
      return "too many contacts";
    case mjWARN_CNSTRFULL:
      return "too many constraints";
    case mjWARN_VGEOMFULL:
      return "too many visual geoms";
    case mjWARN_BADQPOS:
      return "Nan, Inf or huge value in QPOS";
    case mjWARN_BADQVEL:
      return "Nan, Inf or huge value in QVEL";
    case mjWARN_BADQACC:
      return "Nan, Inf or huge value in QACC";
    case mjWARN_BADCTRL:
      return "Nan, Inf or huge value in CTRL";
    default:
      return "unknown MuJoCo warning";
  }
}

}  // namespace wbmo::robot
