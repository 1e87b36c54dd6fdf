# cagebench::mesh: reading, checking, repairing, wrapping, procedural objects, tet meshes.
cagebench_library(mesh PUBLIC_DEPS cagebench_geometry
  PRIVATE_DEPS CGAL::CGAL assimp::assimp TBB::tbb)
