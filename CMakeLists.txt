cmake_minimum_required(VERSION 3.20)
project(cagebench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

option(CAGEBENCH_BUILD_TESTS "Build the tests" ON)
option(CAGEBENCH_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The Python module `cagebench` (python/, pybind11).
option(CAGEBENCH_BUILD_PYTHON "Build the Python module" ON)
# The sanitizer build (scripts/sanitize.sh, docs/sanitizers.md): the project's files compiled with
# AddressSanitizer and UndefinedBehaviorSanitizer at -O1, every program and library linked with
# them. The files of CAGEBENCH_UNINSTRUMENTED are compiled exactly as in the ordinary build (no
# instrumentation, the same flags, so that ccache gives the ordinary build's objects): each only
# hands a mesh to one CGAL algorithm, whose template code alone takes tens of minutes to compile
# instrumented; docs/sanitizers.md says what that leaves unchecked.
option(CAGEBENCH_SANITIZE "Build with -fsanitize=address,undefined (but CAGEBENCH_UNINSTRUMENTED)" OFF)
# EIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen chooses its aligned allocator by __SANITIZE_ADDRESS__ (its
# own header-stored offset under AddressSanitizer, glibc's malloc otherwise), so without it an
# Eigen block allocated in an uninstrumented file and freed in an instrumented one (an inline
# function of either kind may be the one the linker keeps) is freed with the wrong allocator.
set(CAGEBENCH_SANITIZE_FLAGS -fsanitize=address -fsanitize=undefined -fno-omit-frame-pointer -O1
  -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
set(CAGEBENCH_UNINSTRUMENTED mesh/tet_mesh.cpp mesh/wrap.cpp mesh/repair.cpp features/skeleton.cpp)
if(CAGEBENCH_SANITIZE)
  # Targets made by cagebench_library choose per file (cmake/CagebenchLibrary.cmake); every other
  # target of the project is instrumented whole.
  add_compile_options(
    "$<$<NOT:$<BOOL:$<TARGET_PROPERTY:CAGEBENCH_SANITIZE_PER_FILE>>>:${CAGEBENCH_SANITIZE_FLAGS}>")
  add_link_options(-fsanitize=address -fsanitize=undefined)
endif()

include(GNUInstallDirs)
include(cmake/CagebenchLibrary.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(Bullet REQUIRED)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
# Grippers described in URDF (robots/urdf_gripper.cpp).
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Warnings for the project's own code only.
add_library(cagebench_warnings INTERFACE)
target_compile_options(cagebench_warnings INTERFACE -Wall -Wextra)
# Executables that reuse a library's precompiled header are compiled as position-independent
# code like the library (GCC refuses a precompiled header made with other -fpic/-fpie settings).
add_library(cagebench_pch_compatible INTERFACE)
target_compile_options(cagebench_pch_compatible INTERFACE -fPIC)

# Every header is included as "cagebench/FOLDER/FILE.hpp", in the source tree as when
# installed: the build tree's include/cagebench is a link to the source folder.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/include/cagebench SYMBOLIC)
add_library(cagebench_headers INTERFACE)
target_include_directories(cagebench_headers INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS cagebench_headers EXPORT cagebenchTargets)

# The pipeline, one library per folder, each using only those before it:
#   base -> geometry -> mesh -> features, certificate (= core) -> robots -> sim, plan, render
#   -> bench
add_subdirectory(base)
add_subdirectory(geometry)
add_subdirectory(mesh)
add_subdirectory(features)
add_subdirectory(certificate)
add_library(cagebench_core INTERFACE)
add_library(cagebench::core ALIAS cagebench_core)
set_target_properties(cagebench_core PROPERTIES EXPORT_NAME core)
target_link_libraries(cagebench_core INTERFACE cagebench_base cagebench_geometry cagebench_mesh
  cagebench_features cagebench_certificate)
install(TARGETS cagebench_core EXPORT cagebenchTargets)
add_subdirectory(robots)
add_subdirectory(sim)
add_subdirectory(plan)
add_subdirectory(render)
add_subdirectory(bench)

# The tests' commands read and write a cache in the build tree, never the user's: every test
# runs with CAGEBENCH_CACHE_DIR set to this folder (docs/cli.md, Cache).
set(CAGEBENCH_TEST_CACHE_DIR ${PROJECT_BINARY_DIR}/test-cache)

if(CAGEBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The fuzz targets as replay programs of their seed corpus and regression inputs (fuzz/).
  add_subdirectory(fuzz)
endif()

# The Python module (after the tests, which it adds to): the command line's commands with NumPy
# arrays in and out.
if(CAGEBENCH_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installed CMake package: find_package(cagebench) gives cagebench::core, cagebench::robots,
# cagebench::sim and cagebench::render.
include(CMakePackageConfigHelpers)
install(EXPORT cagebenchTargets NAMESPACE cagebench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cagebench)
configure_package_config_file(cmake/cagebenchConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cagebenchConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cagebench)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cagebenchConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cagebenchConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/cagebenchConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cagebench)
