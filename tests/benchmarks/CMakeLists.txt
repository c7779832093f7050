find_package(benchmark REQUIRED)
add_executable(orthodyn-bench orthodyn_bench.cc robot_bench.cc bench_robots.cc batch_bench.cc
  memory_bench.cc)
target_link_libraries(orthodyn-bench PRIVATE orthodyn::orthodyn benchmark::benchmark)
target_include_directories(orthodyn-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Robot/* benchmarks run every URDF found in these folders; a missing folder adds none.
target_compile_definitions(orthodyn-bench PRIVATE
  ORTHODYN_SHARED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots"
  ORTHODYN_BUNDLED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/examples/arm")

# Peer/MuJoCo/* run MuJoCo next to Robot/* where Debian's libmujoco-dev is installed. Without it
# the same benchmarks are registered by a stub and skip, printing the reason found here.
find_package(mujoco CONFIG QUIET)
if(mujoco_FOUND)
  set(ORTHODYN_HAVE_MUJOCO 1)
  # Debian's mujocoTargets.cmake (2.2.2-3) lists /usr/include/libqhull_r/, which only libqhull-dev
  # installs, and libmujoco-dev does not depend on it; CMake refuses an imported target's missing
  # include directory, and MuJoCo's public headers need none of qhull's.
  get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  list(FILTER mujoco_includes EXCLUDE REGEX "libqhull_r/?$")
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_includes}")
  target_sources(orthodyn-bench PRIVATE mujoco_peer_bench.cc)
  target_link_libraries(orthodyn-bench PRIVATE mujoco::mujoco)
  message(STATUS "orthodyn-bench: Peer/MuJoCo/* with MuJoCo ${mujoco_VERSION} (${mujoco_DIR})")
else()
  set(ORTHODYN_HAVE_MUJOCO 0)
  if(CMAKE_DISABLE_FIND_PACKAGE_mujoco)
    set(reason "CMAKE_DISABLE_FIND_PACKAGE_mujoco is set")
  elseif(mujoco_NOT_FOUND_MESSAGE)
    set(reason "${mujoco_NOT_FOUND_MESSAGE}")
  else()
    set(reason "CMake found no mujocoConfig.cmake (set mujoco_DIR for one elsewhere)")
  endif()
  string(REGEX REPLACE "[\"\\\n]" " " reason "${reason}")
  target_sources(orthodyn-bench PRIVATE mujoco_peer_stub.cc)
  target_compile_definitions(orthodyn-bench PRIVATE ORTHODYN_MUJOCO_MISSING="${reason}")
  message(STATUS "orthodyn-bench: Peer/MuJoCo/* will skip: ${reason}")
endif()
target_compile_definitions(orthodyn-bench PRIVATE ORTHODYN_HAVE_MUJOCO=${ORTHODYN_HAVE_MUJOCO})
orthodyn_set_warnings(orthodyn-bench)
