# cagebench_library(NAME
#   [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [PRIVATE_HEADERS ...] [DEFINITIONS ...])
# One folder, one shared library: every .cpp of the folder NAME/ is compiled into
# libcagebench_NAME, exported as cagebench::NAME. Headers of the folder are installed under
# include/cagebench/NAME/ except PRIVATE_HEADERS (file names), which stay in the source tree.
function(cagebench_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS;PRIVATE_HEADERS;DEFINITIONS" ${ARGN})
  set(dir ${PROJECT_SOURCE_DIR}/${name})
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  file(GLOB headers CONFIGURE_DEPENDS ${dir}/*.hpp)
  set(target cagebench_${name})
  add_library(${target} SHARED ${sources})
  add_library(cagebench::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME cagebench_${name}
    INSTALL_RPATH "$ORIGIN")
  target_link_libraries(${target} PUBLIC cagebench_headers ${ARG_PUBLIC_DEPS}
    PRIVATE cagebench_warnings ${ARG_PRIVATE_DEPS})
  # The sanitizer build (CMakeLists.txt, CAGEBENCH_SANITIZE): every file instrumented but those of
  # CAGEBENCH_UNINSTRUMENTED, which keep the ordinary build's flags.
  if(CAGEBENCH_SANITIZE)
    set_target_properties(${target} PROPERTIES CAGEBENCH_SANITIZE_PER_FILE ON)
    foreach(source ${sources})
      file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${source})
      if(NOT relative IN_LIST CAGEBENCH_UNINSTRUMENTED)
        set_property(SOURCE ${source} APPEND PROPERTY COMPILE_OPTIONS ${CAGEBENCH_SANITIZE_FLAGS})
      endif()
    endforeach()
  endif()
  if(ARG_DEFINITIONS)
    target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  endif()
  install(TARGETS ${target} EXPORT cagebenchTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(public_headers)
  foreach(h ${headers})
    get_filename_component(file ${h} NAME)
    if(NOT file IN_LIST ARG_PRIVATE_HEADERS)
      list(APPEND public_headers ${h})
    endif()
  endforeach()
  install(FILES ${public_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cagebench/${name})
endfunction()
