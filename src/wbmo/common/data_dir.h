// Where wbmo finds what it ships (configs/, models/, data/, scripts/plot/) at run time.
//
// Nothing is found through the path of the source tree compiled into the program, so an
// installed or moved wbmo works anywhere. The data folder is, in this order:
//   1. $WBMO_DATA_DIR when it is set (an error if it is not a data folder);
//   2. <prefix>/share/wbmo, for a binary installed under <prefix>: the executable in
//      <prefix>/bin, a library in <prefix>/lib, the Python module in
//      <prefix>/lib/python3/dist-packages (searched up to three folders above the binary);
//   3. for a binary in a build tree: the folder named in the file `wbmo-data-dir`, which CMake
//      writes into the build folder (the source tree; not installed), found the same way.
// A data folder is one that holds configs/lift_box.yaml. "The binary" is the executable, or
// the shared object (the Python module) this code is linked into.
#pragma once

#include <filesystem>
#include <optional>

namespace wbmo {

// The data folder (rules above), or nothing when none is found. Throws wbmo::Error only
// for a WBMO_DATA_DIR that is set but is not a data folder.
std::optional<std::filesystem::path> FindDataDir();

// The data folder; throws wbmo::Error saying how to set one when none is found.
std::filesystem::path DataDir();

// `relative` inside the data folder, e.g. DataPath("configs/lift_box.yaml").
std::filesystem::path DataPath(const std::filesystem::path& relative);

}  // namespace wbmo
