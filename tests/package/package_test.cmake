# The installed package, end to end (ctest "package: ..."; cmake -P with -DBUILD=build tree,
# -DSOURCE=tests/package, -DWORK=scratch folder, -DCLI=the viewaware CLI):
#   1. cmake --install BUILD --prefix WORK/prefix
#   2. configure and build the consumer project (consumer/) against that prefix alone
#   3. `viewaware demo` writes one demo chair; the consumer loads, calibrates and fits it
#   4. its focal length equals what `viewaware calibrate --json` prints for the same file
#      and lies within 2% of the demo's true focal length (demo seed 3: 898.87 px; the
#      consumer gets 898.82); every component got a cuboid; the offscreen frame holds the
#      clear colour
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${prefix}")
foreach(file lib/cmake/viewaware/viewawareConfig.cmake lib/cmake/viewaware/viewawareConfigVersion.cmake
             lib/libsolver.a lib/libviz.a include/viewaware/scene.h include/viewaware/viz/capture.h)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()

# Only the prefix (and the system) is searched: nothing of the build tree leaks in.
run(${CMAKE_COMMAND} -S "${SOURCE}/consumer" -B "${WORK}/consumer" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
string(REGEX MATCH "viewaware_VERSION=([0-9.]+)" _ "${out}")
if(NOT CMAKE_MATCH_1 STREQUAL VERSION)
  message(FATAL_ERROR "viewaware_VERSION is '${CMAKE_MATCH_1}', expected '${VERSION}'")
endif()
run(${CMAKE_COMMAND} --build "${WORK}/consumer" -j 2)

run("${CLI}" demo --out "${WORK}/demo" --category chair --count 1 --seed 3)
file(GLOB annotation "${WORK}/demo/chair/chair_*.json")
list(FILTER annotation EXCLUDE REGEX "truth\\.json$|category\\.json$")
list(GET annotation 0 annotation)
string(REGEX REPLACE "\\.json$" ".truth.json" truth_file "${annotation}")
run("${WORK}/consumer/consumer" "${annotation}")
set(consumer_out "${out}")
message(STATUS "consumer:\n${consumer_out}")
string(REGEX MATCH "focal ([0-9.]+)" _ "${consumer_out}")
set(focal "${CMAKE_MATCH_1}")

run("${CLI}" calibrate "${annotation}" --json)
string(JSON cli_focal GET "${out}" camera focal)
file(READ "${truth_file}" truth)
string(JSON true_focal GET "${truth}" camera focal)
if(focal STREQUAL "")
  message(FATAL_ERROR "no focal line in the consumer's output")
endif()
# Compare as numbers (CMake has no floating-point arithmetic; python3 comes with python3-glad).
execute_process(COMMAND python3 -c
  "import sys; f,c,t=map(float,sys.argv[1:]); sys.exit(0 if abs(f-c)<1e-3 and abs(f-t)<0.02*t else 1)"
  ${focal} ${cli_focal} ${true_focal} RESULT_VARIABLE cmp)
if(NOT cmp EQUAL 0)
  message(FATAL_ERROR "focal ${focal}: the CLI says ${cli_focal}, the truth is ${true_focal}")
endif()
if(NOT consumer_out MATCHES "cuboids [1-9]")
  message(FATAL_ERROR "no cuboids fitted")
endif()
if(NOT consumer_out MATCHES "viz 51 102 153 255")
  message(FATAL_ERROR "the offscreen frame does not hold the clear colour")
endif()
message(STATUS "focal ${focal} (CLI ${cli_focal}, truth ${true_focal})")
