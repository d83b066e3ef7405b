#include "wbmo/common/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

namespace fs = std::filesystem;

bool IsDataDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "configs" / "lift_box.yaml", ec);
}

// The file this code was loaded from: the shared object (the Python module) when it is one,
// else the executable.
fs::path ThisBinary() {
  std::error_code ec;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ThisBinary), &info) != 0 && info.dli_fname != nullptr) {
    const std::string name = info.dli_fname;
    if (name.find(".so") != std::string::npos) {
      const fs::path so = fs::canonical(name, ec);
      if (!ec) return so;
    }
  }
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

// The folder a build tree's `wbmo-data-dir` file names, when `dir` holds one.
std::optional<fs::path> BuildTreeDataDir(const fs::path& dir) {
  std::ifstream in(dir / "wbmo-data-dir");
  std::string line;
  if (!in || !std::getline(in, line) || line.empty()) return std::nullopt;
  if (!IsDataDir(line)) return std::nullopt;
  return fs::path(line);
}

}  // namespace

std::optional<fs::path> FindDataDir() {
  if (const char* env = std::getenv("WBMO_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!IsDataDir(env))
      Fail({"", 0, "WBMO_DATA_DIR"},
           "'{}' is not a wbmo data folder (it has no configs/lift_box.yaml)", env);
    return fs::path(env);
  }
  const fs::path binary = ThisBinary();
  if (binary.empty()) return std::nullopt;
  fs::path dir = binary.parent_path();
  for (int up = 0; up <= 3 && !dir.empty(); ++up, dir = dir.parent_path()) {
    if (IsDataDir(dir / "share" / "wbmo")) return dir / "share" / "wbmo";
    if (auto tree = BuildTreeDataDir(dir)) return tree;
    if (dir == dir.root_path()) break;
  }
  return std::nullopt;
}

fs::path DataDir() {
  if (auto dir = FindDataDir()) return *dir;
  Fail({"", 0, "WBMO_DATA_DIR"},
       "cannot find wbmo's data folder (configs/, models/, data/) from {}: run an installed "
       "wbmo (<prefix>/share/wbmo) or one in its build tree, or set WBMO_DATA_DIR",
       ThisBinary().string());
}

fs::path DataPath(const fs::path& relative) { return DataDir() / relative; }

}  // namespace wbmo
