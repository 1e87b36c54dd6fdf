# cagebench::robots: gripper descriptions and their kinematics (Eigen only).
cagebench_library(robots PUBLIC_DEPS cagebench_geometry nlohmann_json::nlohmann_json
  DEFINITIONS CAGEBENCH_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  CAGEBENCH_INSTALLED_ROBOTS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cagebench/robots")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/pr2_gripper.json ${CMAKE_CURRENT_SOURCE_DIR}/README.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cagebench/robots)
