#include "wbmo/robot/mjcf.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "wbmo/common/error.h"
#include "wbmo/robot/mujoco_messages.h"

namespace wbmo::robot {

namespace fs = std::filesystem;

std::mutex& MujocoXmlMutex() {
  static std::mutex mutex;
  return mutex;
}

MjModelPtr LoadMjcfFile(const fs::path& file) {
  InstallMujocoHandlers();
  char err[1024] = "";
  const std::lock_guard<std::mutex> lock(MujocoXmlMutex());
  MjModelPtr m(mj_loadXML(file.string().c_str(), nullptr, err, sizeof(err)));
  if (!m) Fail({file.string(), 0, ""}, "MuJoCo cannot load the model: {}", err);
  return m;
}

std::string LastModelAsMjcf(const mjModel* m, std::string* error) {
  static std::atomic<int> counter{0};
  const fs::path file = fs::temp_directory_path() /
                        fmt::format("wbmo_mjcf_{}_{}.xml", ::getpid(), counter.fetch_add(1));
  char err[1024] = "";
  const int saved = mj_saveLastXML(file.string().c_str(), m, err, sizeof(err));
  std::string text;
  if (saved) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = in ? ss.str() : std::string();
  }
  std::error_code ec;
  fs::remove(file, ec);
  if (text.empty() && error != nullptr)
    *error = saved ? fmt::format("cannot read back {}", file.string())
                   : fmt::format("mj_saveLastXML: {}", err);
  return text;
}

}  // namespace wbmo::robot
