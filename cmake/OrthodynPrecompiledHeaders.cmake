# Precompiled headers (option ORTHODYN_PRECOMPILE_HEADERS): Eigen's dense headers, fmt and, for the
# tests, GoogleTest are parsed once per target family instead of once per source file, which is
# most of a compile here.
#
# One PCH is built per family and reused (REUSE_FROM) by its other members: the library's rooms
# share orthodyn_core's, the tests share the first test's. GCC accepts a PCH whatever the include
# path and whatever -D defines macros that the precompiled headers never look at (ours are the
# rooms' and tests' own ORTHODYN_* macros); Clang rejects a PCH built with other -D definitions,
# so with Clang every target precompiles its own.
#
# A missing #include can hide behind a PCH: the fuzz preset builds the library without them.

set(ORTHODYN_PCH_LIBRARY_HEADERS <Eigen/Dense> <fmt/format.h> <memory> <string> <vector>)
set(ORTHODYN_PCH_TEST_HEADERS ${ORTHODYN_PCH_LIBRARY_HEADERS} <gmock/gmock.h> <gtest/gtest.h>)

# _orthodyn_pch_reuse(<target> <headers-variable> <owner-property>): the first target of a family
# precompiles the headers, the others reuse its PCH.
function(_orthodyn_pch_reuse target headers owner_property)
  if(NOT ORTHODYN_PRECOMPILE_HEADERS)
    return()
  endif()
  get_property(owner GLOBAL PROPERTY ${owner_property})
  if(owner AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_precompile_headers(${target} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${target} PRIVATE ${${headers}})
    if(NOT owner)
      set_property(GLOBAL PROPERTY ${owner_property} ${target})
    endif()
  endif()
endfunction()

function(orthodyn_precompile_eigen target)
  _orthodyn_pch_reuse(${target} ORTHODYN_PCH_LIBRARY_HEADERS ORTHODYN_PCH_LIBRARY_OWNER)
endfunction()

function(orthodyn_precompile_test_headers target)
  _orthodyn_pch_reuse(${target} ORTHODYN_PCH_TEST_HEADERS ORTHODYN_PCH_TEST_OWNER)
endfunction()
