cmake_minimum_required(VERSION 3.25)
project(wbmo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(WBMO_WERROR "Treat warnings as errors" ON)
option(WBMO_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(WBMO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WBMO_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
# The Python module `import wbmo` (python/); its libraries are then built with -fPIC.
option(WBMO_PYTHON "Build the Python module wbmo (pybind11)" ON)

include(cmake/Warnings.cmake)
include(cmake/Fuzz.cmake)
include(cmake/Dependencies.cmake)
include(cmake/Modules.cmake)

# Modules in dependency order (DESIGN.md): a module may use only those before it.
# Every src/wbmo/<module>/**.cc is compiled into wbmo_<module>; every
# tests/<module>/*_test.cc into wbmo_<module>_tests.
wbmo_module(common  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
wbmo_module(mocap   DEPS wbmo_common LibXml2::LibXml2)
wbmo_module(robot   DEPS wbmo_common mujoco::mujoco tinyxml2::tinyxml2)
wbmo_module(retarget DEPS wbmo_mocap wbmo_robot)
wbmo_module(promp   DEPS wbmo_common)
wbmo_module(qp      DEPS wbmo_common)
wbmo_module(control DEPS wbmo_robot wbmo_qp)
wbmo_module(sim     DEPS wbmo_control wbmo_promp tinyxml2::tinyxml2 ${WBMO_RENDER_LIBS})
wbmo_module(task    DEPS wbmo_sim wbmo_retarget)
wbmo_module(optim   DEPS wbmo_common NLopt::nlopt_cxx)
wbmo_module(bench   DEPS wbmo_task wbmo_optim wbmo_retarget Threads::Threads ${WBMO_MPI_LIBS})

# The build's version (git describe), type and compiler go into the campaign fingerprint.
include(cmake/BuildVersion.cmake)
if(TARGET wbmo_bench)
  wbmo_add_build_info(wbmo_bench)
endif()

# The command-line tool: apps/wbmo/*.cc, subcommands register themselves.
file(GLOB WBMO_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/wbmo/*.cc)
add_executable(wbmo ${WBMO_APP_SOURCES})
target_link_libraries(wbmo PRIVATE ${WBMO_ALL_MODULES} CLI11::CLI11 wbmo_warnings)
target_compile_definitions(wbmo PRIVATE WBMO_VERSION="${PROJECT_VERSION}")

# Install rules, the exported CMake package and the .deb.
include(cmake/Install.cmake)

# Fuzz targets (fuzz/CMakeLists.txt): the regression ctests, or the libFuzzer binaries.
if(WBMO_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(fuzz)
# The Python module (python/CMakeLists.txt: build/<preset>/python/wbmo*.so, its tests, install).
add_subdirectory(python)

if(WBMO_BUILD_TESTS)
  enable_testing()
  wbmo_add_module_tests()
  file(GLOB WBMO_APP_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/apps/*_test.cc)
  if(WBMO_APP_TESTS)
    add_executable(wbmo_apps_tests ${WBMO_APP_TESTS})
    target_link_libraries(wbmo_apps_tests PRIVATE ${WBMO_ALL_MODULES} GTest::gtest_main GTest::gmock wbmo_warnings)
    target_compile_definitions(wbmo_apps_tests PRIVATE WBMO_BINARY="$<TARGET_FILE:wbmo>"
                                                       WBMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(wbmo_apps_tests wbmo)
    gtest_discover_tests(wbmo_apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endif()

if(WBMO_BUILD_BENCH)
  file(GLOB WBMO_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_bench.cc)
  if(WBMO_BENCH_SOURCES)
    # Target wbmo_microbench (the library of module `bench` is wbmo_bench); binary wbmo_bench.
    add_executable(wbmo_microbench ${WBMO_BENCH_SOURCES})
    set_target_properties(wbmo_microbench PROPERTIES OUTPUT_NAME wbmo_bench)
    target_link_libraries(wbmo_microbench PRIVATE ${WBMO_ALL_MODULES} benchmark::benchmark_main wbmo_warnings)
    target_compile_definitions(wbmo_microbench PRIVATE WBMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(ALGLIB_FOUND)
      target_include_directories(wbmo_microbench PRIVATE ${ALGLIB_INCLUDE_DIRS})
      target_link_libraries(wbmo_microbench PRIVATE ${ALGLIB_LIB})
      target_compile_definitions(wbmo_microbench PRIVATE WBMO_HAVE_ALGLIB=1)
    endif()
  endif()
endif()
