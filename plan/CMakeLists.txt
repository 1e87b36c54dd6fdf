# cagebench::plan: the escape planner (OMPL in SE(3), collision by FCL), apart from the physics.
cagebench_library(plan PUBLIC_DEPS cagebench_certificate
  PRIVATE_DEPS ${OMPL_LIBRARIES} fcl TBB::tbb)
target_include_directories(cagebench_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
