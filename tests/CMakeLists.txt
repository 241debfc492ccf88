# One doctest executable per library, one ctest entry per TEST_CASE (doctest_discover_tests).
include("${doctest_DIR}/doctest.cmake")

# viewaware_add_test(NAME SOURCES ... LIBS ... [LABELS ...])
function(viewaware_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE doctest::doctest ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    VIEWAWARE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VIEWAWARE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  viewaware_warnings(${name})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  # doctest_discover_tests splits the listed names at ';' (a CMake list): a TEST_CASE named
  # "a; b" became the ctest entry "a", which ran 0 cases and passed. Refuse such names here.
  foreach(source ${ARG_SOURCES})
    get_filename_component(path "${source}" ABSOLUTE)
    file(STRINGS "${path}" bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${path}: a TEST_CASE name contains ';', which ctest's discovery "
                          "cuts there (the test would run 0 cases): ${bad}")
    endif()
  endforeach()
  doctest_discover_tests(${name} TEST_PREFIX "${name}: "
    PROPERTIES LABELS "${labels}" ENVIRONMENT "LP_NUM_THREADS=2")
endfunction()

# tests/solver/<stage>/ mirrors solver/src/<stage>/.
file(GLOB_RECURSE SOLVER_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/solver/*_test.cpp")
viewaware_add_test(solver_tests
  SOURCES test_main.cpp ${SOLVER_TEST_SOURCES}
  LIBS viewaware::solver)
# Solver tests also exercise private pieces (instrumented_problem.h, cost functors).
target_include_directories(solver_tests PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")
target_link_libraries(solver_tests PRIVATE Ceres::ceres)
# The import tests count Pascal-Part's mask pixels with libmatio's own API (not the importer's)
# and write malformed .mat files with it; the outline tests hand masks over as cv::Mat.
target_link_libraries(solver_tests PRIVATE viewaware::matio viewaware::opencv)

# The demo generator and the evaluation against its truth (solver/src/demo/).
file(GLOB DEMO_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/demo/*_test.cpp")
viewaware_add_test(demo_tests
  SOURCES test_main.cpp ${DEMO_TEST_SOURCES}
  LIBS viewaware::demo)
target_include_directories(demo_tests PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")

if(TARGET viewaware::viz)
  file(GLOB VIZ_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/viz/*_test.cpp")
  if(VIZ_TEST_SOURCES)
    viewaware_add_test(viz_tests
      SOURCES test_main.cpp ${VIZ_TEST_SOURCES}
      LIBS viewaware::viz)
    # The GL-side camera math is private (viz/src/gl_camera.h, GLM); its tests include it.
    target_include_directories(viz_tests PRIVATE "${PROJECT_SOURCE_DIR}/viz/src")
    target_link_libraries(viz_tests PRIVATE glm::glm)
  endif()
  # Golden-image tests (ctest -L snapshot): one process per TEST_CASE, like the unit tests.
  file(GLOB VIZ_SNAPSHOT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/viz/*_snapshot.cpp")
  if(VIZ_SNAPSHOT_SOURCES)
    viewaware_add_test(viz_snapshot_tests
      SOURCES test_main.cpp ${VIZ_SNAPSHOT_SOURCES}
      LIBS viewaware::viz
      LABELS snapshot)
    # `make viz_tests` builds the snapshot tests too, so `ctest -L snapshot` finds them.
    if(TARGET viz_tests)
      add_dependencies(viz_tests viz_snapshot_tests)
    endif()
  endif()
endif()

file(GLOB CLI_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/workbench/*_test.cpp")
list(FILTER CLI_TEST_SOURCES EXCLUDE REGEX ".*/app_[^/]*_test\\.cpp$")
if(NOT TARGET workbench)
  list(FILTER CLI_TEST_SOURCES EXCLUDE REGEX ".*/cli_workbench_test\\.cpp$")
endif()
if(CLI_TEST_SOURCES)
  viewaware_add_test(cli_tests
    SOURCES test_main.cpp ${CLI_TEST_SOURCES}
    LIBS viewaware::solver)
  target_compile_definitions(cli_tests PRIVATE VIEWAWARE_CLI="$<TARGET_FILE:viewaware>")
  add_dependencies(cli_tests viewaware)
  # The workbench's command line shares the CLI's option parsing (cli_workbench_test.cpp).
  if(TARGET workbench)
    target_compile_definitions(cli_tests PRIVATE WORKBENCH_BIN="$<TARGET_FILE:workbench>")
    add_dependencies(cli_tests workbench)
  endif()
endif()

# The workbench app: unit tests (scripts, tour, stages), snapshot goldens rendered headless
# (label snapshot), and a real GLFW window under Xvfb (label window).
if(TARGET viewaware::workbench_app)
  viewaware_add_test(app_unit_tests
    SOURCES test_main.cpp workbench/app_script_test.cpp workbench/app_session_test.cpp
            workbench/app_annotate_test.cpp
            workbench/app_stage_test.cpp
            workbench/app_replay_test.cpp workbench/app_view_test.cpp
            workbench/app_conjoin_test.cpp workbench/app_desktop_test.cpp workbench/app_bn_test.cpp
    LIBS viewaware::workbench_app)
  # The replay test runs `viewaware fit --trace` and `workbench --headless` end to end.
  target_compile_definitions(app_unit_tests PRIVATE VIEWAWARE_CLI="$<TARGET_FILE:viewaware>"
                                                    WORKBENCH_BIN="$<TARGET_FILE:workbench>")
  add_dependencies(app_unit_tests viewaware workbench)
  viewaware_add_test(app_snapshot_tests
    SOURCES test_main.cpp workbench/app_snapshot_test.cpp workbench/app_conjoin_snapshot_test.cpp
            workbench/app_bn_snapshot_test.cpp
    LIBS viewaware::workbench_app LABELS snapshot)
  viewaware_add_test(app_window_tests
    SOURCES test_main.cpp workbench/app_window_test.cpp workbench/app_random_input_test.cpp
    LIBS viewaware::workbench_app LABELS window)
  target_compile_definitions(app_window_tests PRIVATE WORKBENCH_BIN="$<TARGET_FILE:workbench>")
  add_dependencies(app_window_tests workbench)
endif()

# The installed CMake package and an out-of-tree consumer (label package).
if(TARGET viewaware::viz)
  add_subdirectory(package)
endif()

if(VIEWAWARE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
