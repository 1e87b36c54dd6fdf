# cagebench::geometry: the plain types, distances to surfaces, exact polyline predicates.
cagebench_library(geometry PUBLIC_DEPS cagebench_base Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL TBB::tbb
  PRIVATE_HEADERS cgal_bridge.hpp)
