# One GoogleTest executable per tests/test_*.cpp, each linking only the libraries it tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# What each test links beyond GoogleTest; a test not listed links the program's library.
set(test_linking_LIBS cagebench_geometry)
set(test_segment_distance_LIBS cagebench_geometry)
set(test_mesh_io_LIBS cagebench_mesh)
set(test_procedural_LIBS cagebench_mesh)
set(test_packaged_meshes_LIBS cagebench_mesh)
set(test_object_cli_LIBS cagebench_mesh)
set(test_intake_cli_LIBS cagebench_mesh assimp::assimp)
set(test_necks_distance_LIBS cagebench_features CGAL::CGAL)
set(test_repair_LIBS cagebench_features)
set(test_point_cloud_LIBS cagebench_core)
set(test_sim_world_LIBS cagebench_sim)
set(test_suite_LIBS cagebench_base)
set(test_safe_writing_LIBS cagebench_base)
set(test_options_LIBS cagebench_base)
set(test_long_loops_LIBS cagebench_core)
set(test_regular_files_LIBS cagebench_mesh)
set(test_mesh_limits_LIBS cagebench_mesh)
set(test_handles_cli_LIBS cagebench_base)

# Tests whose fixtures compute a shared reference once (SetUpTestSuite) run as one process, so
# that the reference is computed once and not once per test.
set(one_process_tests test_suite test_certificate test_forks)

# The tests' own code (assertions, fixtures, small oracles) is compiled with light optimisation:
# the code under test is the libraries', built as the build type says.
add_library(cagebench_test_options INTERFACE)
target_compile_options(cagebench_test_options INTERFACE $<$<NOT:$<CONFIG:Debug>>:-O1>)

# GoogleTest, GoogleMock, the JSON library and Eigen, parsed once for every test.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/precompiled.cpp "")
add_library(cagebench_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/precompiled.cpp)
target_link_libraries(cagebench_test_pch PRIVATE cagebench_geometry cagebench_warnings
  cagebench_test_options cagebench_pch_compatible GTest::gtest GTest::gmock)
target_precompile_headers(cagebench_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>
  <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry> <filesystem> <functional> <map> <memory>
  <optional> <string> <vector>)

file(GLOB CAGEBENCH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CAGEBENCH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(NOT DEFINED ${name}_LIBS)
    set(${name}_LIBS cagebench_app)
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${${name}_LIBS} cagebench_warnings
    cagebench_test_options cagebench_pch_compatible GTest::gtest_main GTest::gmock)
  target_precompile_headers(${name} REUSE_FROM cagebench_test_pch)
  target_compile_definitions(${name} PRIVATE CAGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAGEBENCH_BINARY="$<TARGET_FILE:cagebench>")
  add_dependencies(${name} cagebench)
  if(name IN_LIST one_process_tests)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "CAGEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      ENVIRONMENT_MODIFICATION "CAGEBENCH_CACHE_DIR=set:${CAGEBENCH_TEST_CACHE_DIR}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "CAGEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      ENVIRONMENT_MODIFICATION "CAGEBENCH_CACHE_DIR=set:${CAGEBENCH_TEST_CACHE_DIR}")
  endif()
endforeach()

# `cmake --install` gives a package that another project finds and links: cagebench::core reads
# a mesh, cagebench::sim synthesises a certified cage.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cube.off
  "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n")
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cube.off)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# The sanitizer build's compile commands (docs/sanitizers.md): every file instrumented but the four
# documented CGAL wrappers, which keep the ordinary build's command line so that ccache shares them.
add_test(NAME sanitizer_build_flags
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_build_flags.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sanitizer_build_flags PROPERTIES TIMEOUT 600)
