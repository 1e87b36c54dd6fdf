# cagebench::sim: the Bullet world, approach-and-close synthesis, escape trials.
cagebench_library(sim PUBLIC_DEPS cagebench_robots cagebench_certificate cagebench_features
  PRIVATE_DEPS ${BULLET_LIBRARIES} TBB::tbb)
target_include_directories(cagebench_sim PRIVATE ${BULLET_INCLUDE_DIRS})
