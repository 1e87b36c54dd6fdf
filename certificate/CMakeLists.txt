# cagebench::certificate: caging loops, S(l), the certificates of Theorems 1 and 2.
cagebench_library(certificate PUBLIC_DEPS cagebench_mesh PRIVATE_DEPS CGAL::CGAL TBB::tbb)
