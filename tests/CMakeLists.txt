include(GoogleTest)

# Test code is compiled at -O1 with its heaviest headers precompiled: it is most of the build,
# and CI builds it three times (Release, sanitized, and the fuzz build's share). The code under
# test keeps the build's optimisation in its libraries; without -ffast-math GCC does not reorder
# floating-point arithmetic at any level, so the tests' own arithmetic gives the same bits.
function(remora_test_compile_options target)
  target_compile_options(${target} PRIVATE -O1)
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <filesystem>
                            <string> <vector>)
endfunction()

add_library(remora_test_support STATIC support/scenes.cpp support/scheme_variants.cpp
            support/solver_process.cpp)
target_include_directories(remora_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(remora_test_support PUBLIC remora_solver)
# support/solver_process runs the solver binary of this build.
target_compile_definitions(remora_test_support PRIVATE
  REMORA_SOLVER_BINARY="$<TARGET_FILE:solver>" REMORA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# One executable per suite; ctest labels select them (ctest -L unit is the quick loop). Extra
# arguments go to gtest_discover_tests; after PROPERTIES, its test properties.
function(remora_test_suite name label)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp")
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE remora_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name}_tests PRIVATE
    REMORA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    REMORA_SOLVER_BINARY="$<TARGET_FILE:solver>")
  add_dependencies(${name}_tests solver)
  remora_test_compile_options(${name}_tests)
  cmake_parse_arguments(SUITE "" "" "PROPERTIES" ${ARGN})
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 ${SUITE_UNPARSED_ARGUMENTS}
                       PROPERTIES LABELS ${label} ${SUITE_PROPERTIES})
endfunction()

remora_test_suite(unit unit)
# The physics tests (whole Sod, Sedov and drag runs against exact solutions) run one OpenMP
# thread each: ctest runs them side by side (make test: -j 2), and two threads each on two
# cores made the label 1.3x slower to run (4 of them: 37.6 s against 28.7 s, 2026-12-18). The
# unit and campaign tests keep every thread, so that the parallel loops are still tested.
remora_test_suite(physics physics PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
remora_test_suite(campaign campaign TEST_FILTER -Slurm*)
# The Slurm backend's tests (campaign/test_slurm.cpp), labelled slurm: those that need a
# cluster (tests/slurm/local-cluster.sh start) skip without one, and take turns on it.
gtest_discover_tests(campaign_tests TEST_FILTER Slurm* TEST_LIST campaign_slurm_tests
                     PROPERTIES LABELS slurm RESOURCE_LOCK local_slurm_cluster
                     DISCOVERY_TIMEOUT 60)
target_link_libraries(campaign_tests PRIVATE remora_campaign)
target_compile_definitions(campaign_tests PRIVATE
  REMORA_CAMPAIGN_BINARY="$<TARGET_FILE:campaign>"
  REMORA_CAMPAIGN_SPECS_DIR="${PROJECT_SOURCE_DIR}/study/campaigns")
add_dependencies(campaign_tests campaign)

# The snapshot as a user's Python sees it.
add_test(NAME snapshot_opens_in_h5py
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/snapshot_h5py.sh $<TARGET_FILE:solver>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(snapshot_opens_in_h5py PROPERTIES LABELS unit)
# Runs, never skips: without python3-yt (`make deps`) it fails, so that CI checks yt's reading.
add_test(NAME snapshot_loads_in_yt
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/snapshot_yt.sh $<TARGET_FILE:solver>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(snapshot_loads_in_yt PROPERTIES LABELS unit)
# The folders of solver/remora/ include only the layers below them (issue 19).
add_test(NAME include_layers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/include_layers.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS unit)
# The study's analysis (study/tests/): pytest over a small database built through the campaign's
# schema. Debian's python3-pytest (`make deps`); no cache folder is left in the sources.
add_test(NAME study_pytest
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/study/tests)
set_tests_properties(study_pytest PROPERTIES LABELS unit)
