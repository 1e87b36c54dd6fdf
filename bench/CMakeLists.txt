# The cagebench program: scenes, suites, tables and JSON (the app library), one file per
# subcommand (cmd_*.cpp) in the executable, so that each registers itself.
file(GLOB CAGEBENCH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER CAGEBENCH_APP_SOURCES EXCLUDE REGEX "/(cmd_[a-z_]+|main|command_line)\\.cpp$")
file(GLOB CAGEBENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_library(cagebench_app STATIC ${CAGEBENCH_APP_SOURCES})
target_link_libraries(cagebench_app PUBLIC cagebench_core cagebench_robots cagebench_sim cagebench_plan
  cagebench_render nlohmann_json::nlohmann_json
  PRIVATE cagebench_warnings TBB::tbb)
set_source_files_properties(versions.cpp PROPERTIES
  COMPILE_DEFINITIONS CAGEBENCH_VERSION="${PROJECT_VERSION}")
# The viewer finds three.js in the source tree's node_modules (package.json, scripts/setup.sh).
set_source_files_properties(viewer.cpp PROPERTIES
  COMPILE_DEFINITIONS CAGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The headers almost every file of the program includes, parsed once (the JSON library, Eigen);
# the executable and the benchmarks reuse the same precompiled header. The command-line library
# is not among them: each file including it compiles its validators' initialisation (some
# seconds of code generation), so only the executable's files include it.
target_precompile_headers(cagebench_app PRIVATE <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry>
  <functional> <map> <memory> <optional> <string> <vector>)

# The subcommands and the command line that runs them (command_line.cpp), compiled in batches (a
# unity build: each command file keeps its own namespace), so that the command-line and JSON
# templates they share are compiled a few times, not once per command. An object library: the
# executable and the Python module (python/) link the same objects, each command registering
# itself.
add_library(cagebench_commands OBJECT command_line.cpp ${CAGEBENCH_CLI_SOURCES})
target_link_libraries(cagebench_commands PUBLIC cagebench_app CLI11::CLI11 TBB::tbb
  PRIVATE cagebench_warnings cagebench_pch_compatible)
target_compile_definitions(cagebench_commands PRIVATE CAGEBENCH_VERSION="${PROJECT_VERSION}"
  CAGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(cagebench_commands REUSE_FROM cagebench_app)
set_target_properties(cagebench_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)

add_executable(cagebench main.cpp)
target_link_libraries(cagebench PRIVATE cagebench_commands cagebench_app cagebench_warnings
  cagebench_pch_compatible CLI11::CLI11 TBB::tbb)
set_target_properties(cagebench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS cagebench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmarks (Google Benchmark): one executable per bench_*.cpp.
if(CAGEBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB CAGEBENCH_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_*.cpp)
  foreach(src ${CAGEBENCH_BENCHES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE cagebench_app cagebench_warnings
      cagebench_pch_compatible benchmark::benchmark TBB::tbb)
    target_compile_definitions(${name} PRIVATE CAGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_precompile_headers(${name} REUSE_FROM cagebench_app)
  endforeach()
endif()
