target_include_directories(orthodyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# One file per joint type: globbing keeps adding a built-in joint a change of one .h and one .cc.
file(GLOB ORTHODYN_JOINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
target_sources(orthodyn PRIVATE ${ORTHODYN_JOINT_SOURCES})
