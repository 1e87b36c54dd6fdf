# cagebench::robots: gripper descriptions (JSON, or URDF with an annotation) and their
# kinematics. The URDF parser and the mesh reader stay private.
cagebench_library(robots PUBLIC_DEPS cagebench_geometry nlohmann_json::nlohmann_json
  PRIVATE_DEPS cagebench_mesh urdfdom::urdfdom_model
  DEFINITIONS CAGEBENCH_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  CAGEBENCH_INSTALLED_ROBOTS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cagebench/robots")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/pr2_gripper.json ${CMAKE_CURRENT_SOURCE_DIR}/README.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cagebench/robots)
# The grippers described in URDF, their annotations and meshes.
file(GLOB urdf_grippers ${CMAKE_CURRENT_SOURCE_DIR}/*.urdf ${CMAKE_CURRENT_SOURCE_DIR}/*.urdf.json)
install(FILES ${urdf_grippers} DESTINATION ${CMAKE_INSTALL_DATADIR}/cagebench/robots)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/meshes
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cagebench/robots)
