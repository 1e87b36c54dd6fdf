# cagebench::features: the distance field, necks, the curve skeleton and double forks.
cagebench_library(features PUBLIC_DEPS cagebench_mesh
  PRIVATE_DEPS CGAL::CGAL TBB::tbb DEFINITIONS CGAL_EIGEN3_ENABLED)
