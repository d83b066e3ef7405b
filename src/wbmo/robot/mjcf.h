// MuJoCo's XML reader and writer, serialized.
//
// MuJoCo 2.2.2 keeps global state between them: mj_loadXML stores the parsed model as the
// "last model", which mj_saveLastXML writes back as MJCF (its numbers with 6 significant
// digits, <include>s inlined). Every XML load and save of wbmo holds MujocoXmlMutex(), so
// that the model written back is the one just loaded.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include <mujoco/mujoco.h>

namespace wbmo::robot {

std::mutex& MujocoXmlMutex();

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;

// Loads an MJCF (or URDF) file, holding MujocoXmlMutex(). Throws wbmo::Error naming the file,
// with MuJoCo's message.
MjModelPtr LoadMjcfFile(const std::filesystem::path& file);

// The last loaded model `m` written back as MJCF text (mj_saveLastXML through a temporary
// file). The caller holds MujocoXmlMutex() since it loaded `m`. Returns "" and sets *error
// when MuJoCo cannot write it.
std::string LastModelAsMjcf(const mjModel* m, std::string* error);

}  // namespace wbmo::robot
