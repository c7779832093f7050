# io/: URDF through urdfdom (DESIGN §7), Robot and the scene file; sees every room. urdfdom,
# console_bridge, tinyxml and tinyxml2 stay private: no public orthodyn header includes them, so
# consumers of orthodyn need none of them.
orthodyn_add_room(io DEPENDS solvers SOURCES
  src/console_capture.cc
  src/robot.cc
  src/scene_bodies_joints.cc
  src/scene_document.cc
  src/scene_error.cc
  src/scene_forces.cc
  src/scene_include.cc
  src/scene_loader.cc
  src/scene_measure_error.cc
  src/scene_reference.cc
  src/scene_settings.cc
  src/scene_state.cc
  src/urdf_conversion.cc
  src/urdf_coordinates.cc
  src/urdf_document.cc
  src/urdf_error.cc
  src/urdf_inertial.cc
  src/urdf_loader.cc
  src/urdf_tree.cc)
# urdfdom::urdfdom_model brings console_bridge::console_bridge, urdfdom_headers and tinyxml (v1,
# built with TIXML_USE_STL on Debian) through its interface.
target_link_libraries(orthodyn_io PRIVATE urdfdom::urdfdom_model)
# The scene file (scene.h) is read with tinyxml2 (v2, for its element line numbers), private too.
find_package(tinyxml2 CONFIG REQUIRED)
target_link_libraries(orthodyn_io PRIVATE tinyxml2::tinyxml2)

# The `orthodyn` command (target orthodyn-cli).
add_subdirectory(cli)
