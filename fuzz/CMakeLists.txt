# Fuzz targets: one <target>_fuzz.cc per reader (fuzz_target.h says what a finding is).
#
# With the tests (every build): wbmo_fuzz_regressions, all targets in one binary without
# libFuzzer, and one ctest per target, fuzz_regression.<target>, running every file of
# tests/data/fuzz_regressions/<target>/ (inputs a fuzzer once crashed on) and of
# fuzz/corpus/<target>/ (the seed corpus) through it.
# With WBMO_FUZZ (the `fuzz` preset: clang-14 + libFuzzer + ASan/UBSan): fuzz_<target>, one
# libFuzzer binary per target; fuzz/run.sh runs them.
set(WBMO_FUZZ_TARGETS bvh mvnx lift_box_config robot_yaml promp_json weights_json unit_file)

if(WBMO_FUZZ)
  foreach(t ${WBMO_FUZZ_TARGETS})
    add_executable(fuzz_${t} ${t}_fuzz.cc)
    target_link_libraries(fuzz_${t} PRIVATE ${WBMO_ALL_MODULES} wbmo_warnings)
    target_compile_definitions(fuzz_${t} PRIVATE WBMO_LIBFUZZER=1
                                                 WBMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
elseif(WBMO_BUILD_TESTS)
  set(sources "")
  foreach(t ${WBMO_FUZZ_TARGETS})
    list(APPEND sources ${t}_fuzz.cc)
  endforeach()
  add_executable(wbmo_fuzz_regressions regression_main.cc ${sources})
  target_link_libraries(wbmo_fuzz_regressions PRIVATE ${WBMO_ALL_MODULES} wbmo_warnings)
  target_compile_definitions(wbmo_fuzz_regressions PRIVATE WBMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(t ${WBMO_FUZZ_TARGETS})
    add_test(NAME fuzz_regression.${t}
             COMMAND wbmo_fuzz_regressions ${t}
                     ${PROJECT_SOURCE_DIR}/tests/data/fuzz_regressions/${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(fuzz_regression.${t} PROPERTIES TIMEOUT 600)
  endforeach()
endif()
