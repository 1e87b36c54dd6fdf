# The Python module `cagebench` (pybind11): the package python/cagebench and the extension
# cagebench._cagebench, assembled in the build tree's python/ folder (scripts/setup.sh puts that
# folder on the path of `python3`). Built for Debian's interpreter, /usr/bin/python3, unless
# Python3_EXECUTABLE names another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(CAGEBENCH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(CAGEBENCH_PYTHON_DIR ${CAGEBENCH_PYTHON_DIR} PARENT_SCOPE)
pybind11_add_module(_cagebench MODULE NO_EXTRAS module.cpp)
target_link_libraries(_cagebench PRIVATE cagebench_commands cagebench_app cagebench_warnings
  CLI11::CLI11 TBB::tbb)
set_target_properties(_cagebench PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CAGEBENCH_PYTHON_DIR}/cagebench)

# The package's Python files, copied next to the extension.
file(GLOB CAGEBENCH_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cagebench/*.py)
set(copied)
foreach(src ${CAGEBENCH_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${CAGEBENCH_PYTHON_DIR}/cagebench/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${CAGEBENCH_PYTHON_DIR}/cagebench/${name}
    DEPENDS ${src})
  list(APPEND copied ${CAGEBENCH_PYTHON_DIR}/cagebench/${name})
endforeach()
add_custom_target(cagebench_python ALL DEPENDS ${copied} _cagebench)

if(CAGEBENCH_BUILD_TESTS)
  # The Python tests (pytest), with the module and the program of this build.
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CAGEBENCH_PYTHON_DIR};CAGEBENCH_EXE=$<TARGET_FILE:cagebench>;CAGEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;CAGEBENCH_CACHE_DIR=${CAGEBENCH_TEST_CACHE_DIR}")
  # The viewer page in headless chromium against the off-screen render of the same scene.
  add_test(NAME viewer_browser
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser_viewer.py)
  set_tests_properties(viewer_browser PROPERTIES ENVIRONMENT
    "CAGEBENCH_EXE=$<TARGET_FILE:cagebench>;CAGEBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CAGEBENCH_CACHE_DIR=${CAGEBENCH_TEST_CACHE_DIR}")
endif()
