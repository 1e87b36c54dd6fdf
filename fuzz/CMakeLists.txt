# Fuzz targets, one per kind of input file the program reads (fuzz/README.md). Two builds:
#
# - Inside the project (tests on): each target is linked with replay_main.cpp, and the test
#   fuzz_replay_NAME runs it on its seed corpus (fuzz/corpus/NAME) and its kept regression inputs
#   (tests/fuzz_regressions/NAME), so that every test run, and the sanitizer build, replays them.
# - As a project of its own (cmake -S fuzz, clang; scripts/fuzz.sh): each target is a libFuzzer
#   program. The sources of the readers under test are compiled into it with libFuzzer's coverage
#   instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer; everything else (geometry,
#   CGAL, the simulation the readers' headers name) comes from the libraries of an ordinary build
#   of the project, CAGEBENCH_LIBRARY_BUILD, whose same functions the instrumented ones replace.
#   That keeps the fuzz build to a few files instead of a second sanitized build of everything.
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(cagebench_fuzz LANGUAGES C CXX)
  set(CAGEBENCH_FUZZ_PROGRAMS ON)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "the fuzz programs need clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(CAGEBENCH_LIBRARY_BUILD "" CACHE PATH "A built cagebench build folder whose libraries the fuzz programs link")
  if(NOT EXISTS "${CAGEBENCH_LIBRARY_BUILD}/bench/libcagebench_app.a")
    message(FATAL_ERROR "CAGEBENCH_LIBRARY_BUILD: expected a built cagebench build folder "
      "(with bench/libcagebench_app.a), got '${CAGEBENCH_LIBRARY_BUILD}'")
  endif()
  get_filename_component(PROJECT_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} DIRECTORY)
  set(CMAKE_BUILD_RPATH_USE_ORIGIN OFF)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(CGAL REQUIRED)
  find_package(assimp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(TBB REQUIRED)
  find_package(Bullet REQUIRED)
  find_package(ompl REQUIRED)
  find_package(fcl REQUIRED)
  find_package(PkgConfig REQUIRED)
  enable_testing()

  # The readers under test, instrumented (an object library: every object is linked whole, so that
  # no uninstrumented copy of these files is taken from the program's library).
  # EIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen blocks allocated here and in the ordinary build's
  # libraries use one allocator (CMakeLists.txt, CAGEBENCH_SANITIZE_FLAGS).
  set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -gline-tables-only -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_library(cagebench_fuzzed_readers OBJECT
    ${PROJECT_SOURCE_DIR}/base/atomic_file.cpp ${PROJECT_SOURCE_DIR}/base/json_file.cpp
    ${PROJECT_SOURCE_DIR}/base/json_read.cpp ${PROJECT_SOURCE_DIR}/base/printable.cpp
    ${PROJECT_SOURCE_DIR}/geometry/json_points.cpp
    ${PROJECT_SOURCE_DIR}/mesh/io.cpp ${PROJECT_SOURCE_DIR}/mesh/point_cloud.cpp
    ${PROJECT_SOURCE_DIR}/robots/gripper.cpp ${PROJECT_SOURCE_DIR}/certificate/loop.cpp
    ${PROJECT_SOURCE_DIR}/bench/scene.cpp ${PROJECT_SOURCE_DIR}/bench/names.cpp
    ${PROJECT_SOURCE_DIR}/bench/intake_json.cpp ${PROJECT_SOURCE_DIR}/bench/feature_json.cpp
    ${PROJECT_SOURCE_DIR}/bench/tool_files.cpp ${PROJECT_SOURCE_DIR}/bench/escape_scene.cpp
    ${PROJECT_SOURCE_DIR}/bench/plan_json.cpp ${PROJECT_SOURCE_DIR}/bench/stage_results.cpp
    ${PROJECT_SOURCE_DIR}/bench/suite.cpp ${PROJECT_SOURCE_DIR}/bench/table.cpp)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/mesh/point_cloud.cpp PROPERTIES
    COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
  include(GNUInstallDirs)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/robots/gripper.cpp PROPERTIES
    COMPILE_DEFINITIONS "CAGEBENCH_ROBOTS_DIR=\"${PROJECT_SOURCE_DIR}/robots\";CAGEBENCH_INSTALLED_ROBOTS_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/cagebench/robots\"")
  target_include_directories(cagebench_fuzzed_readers PUBLIC ${CAGEBENCH_LIBRARY_BUILD}/include ${OMPL_INCLUDE_DIRS}
    ${BULLET_INCLUDE_DIRS})
  target_compile_options(cagebench_fuzzed_readers PUBLIC ${fuzz_flags} -O1)
  target_link_libraries(cagebench_fuzzed_readers PUBLIC Eigen3::Eigen CGAL::CGAL assimp::assimp
    nlohmann_json::nlohmann_json TBB::tbb ${OMPL_LIBRARIES})
  # The rest of the program, as the ordinary build made it.
  set(library_build_libraries ${CAGEBENCH_LIBRARY_BUILD}/bench/libcagebench_app.a)
  foreach(lib render plan sim robots certificate features mesh geometry base)
    list(APPEND library_build_libraries ${CAGEBENCH_LIBRARY_BUILD}/${lib}/libcagebench_${lib}.so)
  endforeach()
endif()

# Every fuzz program (ninja fuzz_targets).
add_custom_target(fuzz_targets)
# What the targets share: the scratch files, and (replay build) the replay main.
add_library(cagebench_fuzz_input STATIC fuzz_input.cpp)
if(CAGEBENCH_FUZZ_PROGRAMS)
  target_link_libraries(cagebench_fuzz_input PUBLIC cagebench_fuzzed_readers)
else()
  target_link_libraries(cagebench_fuzz_input PUBLIC cagebench_base PRIVATE cagebench_warnings)
  add_library(cagebench_fuzz_replay OBJECT replay_main.cpp)
  target_link_libraries(cagebench_fuzz_replay PRIVATE cagebench_warnings)
endif()

# The regression folders, looked for again at every build (a new folder reconfigures).
file(GLOB fuzz_regression_dirs CONFIGURE_DEPENDS LIST_DIRECTORIES true
  ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/*)

# cagebench_fuzz_target(NAME SOURCE LIBRARY [EXTENSION]): the program fuzz_NAME from SOURCE
# linked with LIBRARY (replay build); EXTENSION (mesh and cloud readers) is the input's extension.
function(cagebench_fuzz_target name source library)
  set(target fuzz_${name})
  add_executable(${target} ${source})
  target_compile_definitions(${target} PRIVATE CAGEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARGC GREATER 3)
    target_compile_definitions(${target} PRIVATE CAGEBENCH_FUZZ_EXTENSION="${ARGV3}")
  endif()
  add_dependencies(fuzz_targets ${target})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/${name})
  if(regressions IN_LIST fuzz_regression_dirs)
    list(APPEND inputs ${regressions})
  endif()
  if(CAGEBENCH_FUZZ_PROGRAMS)
    target_link_libraries(${target} PRIVATE cagebench_fuzz_input ${library_build_libraries}
      ${BULLET_LIBRARIES} ${OMPL_LIBRARIES} fcl TBB::tbb)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    # -runs=0: run every input of the folders once, then stop.
    add_test(NAME fuzz_replay_${name} COMMAND ${target} -runs=0 ${inputs})
  else()
    target_link_libraries(${target} PRIVATE ${library} cagebench_fuzz_input cagebench_fuzz_replay
      cagebench_warnings)
    add_test(NAME fuzz_replay_${name} COMMAND ${target} ${inputs})
  endif()
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "CAGEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

foreach(format off obj stl ply gltf glb dae)
  cagebench_fuzz_target(mesh_${format} fuzz_mesh.cpp cagebench_mesh ${format})
endforeach()
foreach(format xyz pts ply pcd)
  cagebench_fuzz_target(cloud_${format} fuzz_cloud.cpp cagebench_mesh ${format})
endforeach()
cagebench_fuzz_target(gripper fuzz_gripper.cpp cagebench_robots)
foreach(name scene suite neck fork loop poses boxes plan scene_result results)
  cagebench_fuzz_target(${name} fuzz_${name}.cpp cagebench_app)
endforeach()
