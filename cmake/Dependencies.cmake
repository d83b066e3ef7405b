# Every external dependency is a Debian 12 package (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(mujoco REQUIRED)          # needs libqhull-dev installed
find_package(tinyxml2 REQUIRED CONFIG) # URDF import; keyframes.xml of `wbmo export` (MuJoCo links it too)
find_package(LibXml2 REQUIRED)         # the MVNX reader (xmlTextReader)
find_package(NLopt REQUIRED CONFIG NAMES NLopt PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)  # AGS: nlopt_cxx only
if(WBMO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(WBMO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
find_package(ALGLIB QUIET)             # reference QP solver in tests and benchmarks only

# Offscreen rendering for videos: EGL (surfaceless Mesa) or OSMesa.
find_library(WBMO_EGL_LIB EGL)
find_library(WBMO_OSMESA_LIB OSMesa)
set(WBMO_RENDER_LIBS "")
if(WBMO_EGL_LIB)
  list(APPEND WBMO_RENDER_LIBS ${WBMO_EGL_LIB})
endif()
if(WBMO_OSMESA_LIB)
  list(APPEND WBMO_RENDER_LIBS ${WBMO_OSMESA_LIB})
endif()

# MPI is optional: the campaign runs across hosts when it is found.
find_package(MPI QUIET COMPONENTS CXX)
set(WBMO_MPI_LIBS "")
if(MPI_CXX_FOUND)
  set(WBMO_MPI_LIBS MPI::MPI_CXX)
endif()
