# WBMO_FUZZ (the `fuzz` preset, clang only): every wbmo target is compiled with libFuzzer's
# coverage instrumentation and ASan/UBSan; fuzz/CMakeLists.txt then builds the fuzz_<target>
# binaries.
option(WBMO_FUZZ "Build the libFuzzer targets under fuzz/ (clang)" OFF)
if(WBMO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WBMO_FUZZ needs clang (cmake --preset fuzz uses clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
