# Runs orthodyn-urdf-fuzzer for MAX_TOTAL_TIME seconds on a fresh corpus; the ctest test
# fuzz.urdf_loader (CMakeLists.txt here) calls it as
#
#   cmake -DFUZZER=<exe> -DSEED_DIR=<dir> -DSHARED_ROBOTS=<dir> -DDICT=<file> -DCORPUS=<dir>
#         -DARTIFACTS=<dir> [-DMAX_TOTAL_TIME=60] [-DSEED=1] [-DRUNS=60000] -P run_fuzzer.cmake
#
# and fails when the fuzzer exits non-zero: a crash, a sanitizer report, a leak, an input slower
# than -timeout or heavier than -rss_limit_mb. With SEED (and RUNS) the run follows about the same
# inputs each time; without them libFuzzer draws a seed and runs for MAX_TOTAL_TIME, which is how
# to explore for longer:
#
#   cmake -DFUZZER=... (as above) -DMAX_TOTAL_TIME=3600 -P run_fuzzer.cmake

foreach(var FUZZER SEED_DIR SHARED_ROBOTS DICT CORPUS ARTIFACTS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED MAX_TOTAL_TIME)
  set(MAX_TOTAL_TIME 60)
endif()

# Fresh every run, so that each CI run starts from the same seeds and its result depends on this
# tree alone, not on what an earlier run happened to keep.
file(REMOVE_RECURSE "${CORPUS}")
file(MAKE_DIRECTORY "${CORPUS}" "${ARTIFACTS}")

# Prefixed names: a local seed and a shared robot may have the same file name.
file(GLOB local_seeds "${SEED_DIR}/*.urdf")
foreach(seed IN LISTS local_seeds)
  get_filename_component(name "${seed}" NAME)
  file(COPY_FILE "${seed}" "${CORPUS}/seed-${name}")
endforeach()
list(LENGTH local_seeds num_local)
if(IS_DIRECTORY "${SHARED_ROBOTS}")
  file(GLOB robots "${SHARED_ROBOTS}/*.urdf")
  foreach(robot IN LISTS robots)
    get_filename_component(name "${robot}" NAME)
    file(COPY_FILE "${robot}" "${CORPUS}/robot-${name}")
  endforeach()
  list(LENGTH robots num_robots)
  message(STATUS "run_fuzzer: corpus: ${num_local} seeds from ${SEED_DIR}, ${num_robots} robots "
                 "from ${SHARED_ROBOTS}")
elseif(NOT "$ENV{CI}" STREQUAL "")
  # Under CI a missing folder is a broken checkout, as for the tests (tests/testing/shared_robots.h).
  message(FATAL_ERROR "run_fuzzer.cmake: the shared robots are not at ${SHARED_ROBOTS}, and CI is "
                      "set")
else()
  message(STATUS "run_fuzzer: ${SHARED_ROBOTS} does not exist; corpus: the ${num_local} seeds "
                 "from ${SEED_DIR} only")
endif()
file(GLOB corpus "${CORPUS}/*")
if(NOT corpus)
  message(FATAL_ERROR "run_fuzzer.cmake: no seed (*.urdf) found in ${SEED_DIR} or ${SHARED_ROBOTS}")
endif()

# Artifacts of earlier runs stay (they may be someone's reproducer); the failure message names only
# the ones this run wrote.
file(GLOB artifacts_before "${ARTIFACTS}/*")
set(determinism "")
if(DEFINED SEED)
  list(APPEND determinism "-seed=${SEED}")
endif()
if(DEFINED RUNS)
  list(APPEND determinism "-runs=${RUNS}")
endif()
execute_process(
  COMMAND "${FUZZER}" ${determinism} -max_total_time=${MAX_TOTAL_TIME} -rss_limit_mb=2048 -timeout=10
          "-dict=${DICT}" "-artifact_prefix=${ARTIFACTS}/" -print_final_stats=1 "${CORPUS}"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  file(GLOB artifacts_after "${ARTIFACTS}/*")
  if(artifacts_before)
    list(REMOVE_ITEM artifacts_after ${artifacts_before})
  endif()
  list(JOIN artifacts_after "\n  " written)
  message(FATAL_ERROR "orthodyn-urdf-fuzzer exited with ${status}. The input(s) it saved:\n"
                      "  ${written}\nReproduce with: ${FUZZER} <input>")
endif()
