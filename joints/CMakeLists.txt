# joints/: the built-in joints, the registry and the plugin loader; sees core and itself.
# One file per joint type: globbing keeps adding a built-in joint a change of one .h and one .cc.
file(GLOB ORTHODYN_JOINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
orthodyn_add_room(joints SOURCES ${ORTHODYN_JOINT_SOURCES} DEPENDS core)
# dlopen() for JointRegistry::LoadPlugin().
target_link_libraries(orthodyn_joints PRIVATE ${CMAKE_DL_LIBS})
