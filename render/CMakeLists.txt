# cagebench::render: off-screen images, no Bullet. The drawing itself is the module
# libcagebench_render_gl (render/opengl/, linked with OSMesa), which libcagebench_render loads
# from its own folder on the first image (draw_views.hpp): a program that draws nothing never
# loads the OpenGL driver.
cagebench_library(render PUBLIC_DEPS cagebench_robots PRIVATE_DEPS ${CMAKE_DL_LIBS}
  PRIVATE_HEADERS draw_views.hpp)
add_library(cagebench_render_gl MODULE opengl/draw_views.cpp)
set_target_properties(cagebench_render_gl PROPERTIES OUTPUT_NAME cagebench_render_gl PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} INSTALL_RPATH "$ORIGIN")
target_link_libraries(cagebench_render_gl PRIVATE cagebench_headers cagebench_base cagebench_warnings
  PkgConfig::OSMESA Eigen3::Eigen)
# Whoever links the renderer gets the module built too.
add_dependencies(cagebench_render cagebench_render_gl)
install(TARGETS cagebench_render_gl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
