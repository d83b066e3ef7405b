// One fuzz target = one function from bytes to nothing that must never crash: every input is
// either accepted or rejected with wbmo::Error (the project's "clean error naming the file").
// Anything else escaping (another exception type, a signal, a sanitizer report, a hang) is a
// finding.
//
//   WBMO_FUZZ_TARGET(bvh) { ... use data, size ...; return 0; }
//
// Built with -DWBMO_LIBFUZZER (the `fuzz` preset) the file is a libFuzzer binary
// (LLVMFuzzerTestOneInput); otherwise the target registers itself under its name and
// fuzz/regression_main.cc runs files through it (the ctest of tests/data/fuzz_regressions/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <unistd.h>

#include "wbmo/common/error.h"

namespace wbmo::fuzz {

using Target = int (*)(const std::uint8_t* data, std::size_t size);

inline std::map<std::string, Target>& Targets() {
  static std::map<std::string, Target> targets;
  return targets;
}

struct Registrar {
  Registrar(const char* name, Target t) { Targets()[name] = t; }
};

// Runs `parse` and swallows wbmo::Error only: a rejected input is fine, nothing else is.
template <typename F>
int AcceptOrReject(F&& parse) {
  try {
    parse();
  } catch (const wbmo::Error&) {
  }
  return 0;
}

// A file of this process holding `data` (for readers that take a path), named `name`.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& name) {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::exists("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("wbmo_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace wbmo::fuzz

#ifdef WBMO_LIBFUZZER
#define WBMO_FUZZ_TARGET(name)                                                        \
  static int WbmoFuzz_##name(const std::uint8_t* data, std::size_t size);             \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return WbmoFuzz_##name(data, size);                                               \
  }                                                                                   \
  static int WbmoFuzz_##name(const std::uint8_t* data, std::size_t size)
#else
#define WBMO_FUZZ_TARGET(name)                                                             \
  static int WbmoFuzz_##name(const std::uint8_t* data, std::size_t size);                  \
  static const ::wbmo::fuzz::Registrar wbmo_fuzz_registrar_##name(#name, WbmoFuzz_##name); \
  static int WbmoFuzz_##name(const std::uint8_t* data, std::size_t size)
#endif
