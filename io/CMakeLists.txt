# io/: URDF through urdfdom (DESIGN §7) and Robot; sees every room. urdfdom, console_bridge and
# tinyxml stay private: no public orthodyn header includes them, so consumers of orthodyn need none
# of them.
orthodyn_add_room(io DEPENDS solvers SOURCES
  src/console_capture.cc
  src/robot.cc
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

# The `orthodyn` command (target orthodyn-cli).
add_subdirectory(cli)
