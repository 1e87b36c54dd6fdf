# cagebench::mesh: reading, checking, repairing, wrapping, procedural objects, tet meshes.
cagebench_library(mesh PUBLIC_DEPS cagebench_geometry
  PRIVATE_DEPS CGAL::CGAL assimp::assimp TBB::tbb)
# Point-cloud reconstruction uses CGAL's Eigen-based solvers (normal fitting, Poisson).
set_source_files_properties(point_cloud.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
