cmake_minimum_required(VERSION 3.25)
project(orthodyn VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Multibody dynamics in maximal coordinates without parametrized rotations")

# Tests, benchmarks and examples default on only when orthodyn is the top-level project (fmt's rule),
# so a parent project that adds us with add_subdirectory() does not build them.
set(ORTHODYN_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(ORTHODYN_BUILD_TESTS "Build the GoogleTest suite" ${ORTHODYN_IS_TOP_LEVEL})
option(ORTHODYN_BUILD_BENCHMARKS "Build orthodyn-bench (Google Benchmark)" ${ORTHODYN_IS_TOP_LEVEL})
option(ORTHODYN_BUILD_EXAMPLES "Build the example programs" ${ORTHODYN_IS_TOP_LEVEL})
option(ORTHODYN_WERROR "Treat warnings in orthodyn's own targets as errors" OFF)
option(ORTHODYN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ORTHODYN_BUILD_FUZZER "Build the URDF fuzzer (libFuzzer, Clang) and instrument for it" OFF)
option(ORTHODYN_PRECOMPILE_HEADERS "Precompile Eigen, fmt and GoogleTest for the library and tests" ON)
option(ORTHODYN_UNITY_BUILD "Compile each test executable's sources as one unit (UNITY_BUILD)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# A default build type only for our own build: a parent project's choice, even an empty one, is
# its own.
if(ORTHODYN_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(GenerateExportHeader)
include(CMakePackageConfigHelpers)
include(OrthodynWarnings)
include(OrthodynPrecompiledHeaders)
include(OrthodynRoom)
include(OrthodynInstallRpath)
include(orthodynJointPlugin)

if(ORTHODYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer is guided by coverage counters in the code it explores, the library, so everything is
# compiled with them; only the fuzzer links libFuzzer itself (tests/fuzz, which also checks for
# Clang).
if(ORTHODYN_BUILD_FUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(fmt REQUIRED)
find_package(urdfdom REQUIRED)

# One shared library: plugins derive from classes it exports (DESIGN §7, STYLE "dlopen plugins").
# Its objects come from the rooms (cmake/OrthodynRoom.cmake), each an OBJECT library that sees only
# the rooms before it: core <- joints <- solvers <- io.
add_library(orthodyn SHARED)
add_library(orthodyn::orthodyn ALIAS orthodyn)
set_target_properties(orthodyn PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                          EXPORT_NAME orthodyn LINKER_LANGUAGE CXX)
generate_export_header(orthodyn BASE_NAME ORTHODYN
                       EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/generated/orthodyn/export.h)
target_include_directories(orthodyn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(orthodyn PUBLIC Eigen3::Eigen fmt::fmt)
orthodyn_set_warnings(orthodyn)

add_subdirectory(core)
add_subdirectory(joints)
add_subdirectory(solvers)
add_subdirectory(io)

install(TARGETS orthodyn EXPORT orthodynTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/orthodyn/export.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/orthodyn)

# orthodyn::testing, the joint conformance suite for plugin authors (joints/testing); it needs
# GoogleTest, so it exists only where GoogleTest does.
if(ORTHODYN_BUILD_TESTS)
  find_package(GTest REQUIRED)
else()
  find_package(GTest QUIET)
endif()
if(TARGET GTest::gtest)
  add_subdirectory(joints/testing)
endif()

set(ORTHODYN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/orthodyn)
install(EXPORT orthodynTargets NAMESPACE orthodyn:: DESTINATION ${ORTHODYN_CMAKE_DIR})
configure_package_config_file(cmake/orthodynConfig.cmake.in
  ${PROJECT_BINARY_DIR}/orthodynConfig.cmake INSTALL_DESTINATION ${ORTHODYN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/orthodynConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/orthodynConfig.cmake
              ${PROJECT_BINARY_DIR}/orthodynConfigVersion.cmake
              cmake/orthodynJointPlugin.cmake
              cmake/orthodyn_plugin_exports.map
        DESTINATION ${ORTHODYN_CMAKE_DIR})

if(ORTHODYN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ORTHODYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ORTHODYN_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
endif()
if(ORTHODYN_BUILD_FUZZER)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
