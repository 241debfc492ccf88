# Google Benchmark programs: figures are printed, never asserted (no flaky timed tests).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source ${BENCH_SOURCES})
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE benchmark::benchmark viewaware::solver viewaware::demo)
  if(TARGET viewaware::viz)
    target_link_libraries(${name} PRIVATE viewaware::viz)
  endif()
  if(name STREQUAL "workbench_bench" AND TARGET viewaware::workbench_app)
    target_link_libraries(${name} PRIVATE viewaware::workbench_app)
  endif()
  viewaware_warnings(${name})
endforeach()
# The observer benchmark measures InstrumentedProblem itself (a private solver header).
if(TARGET fit_observer_bench)
  target_include_directories(fit_observer_bench PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")
  target_link_libraries(fit_observer_bench PRIVATE Ceres::ceres)
endif()
# The proxy-fit benchmark lifts its initial cuboids once (internal::InitialCuboids).
target_include_directories(proxy_fit_bench PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")
# The real-photograph accuracy report (a plain main that prints tables; ../shared/realdata).
add_executable(realdata_report realdata_report.cpp)
target_link_libraries(realdata_report PRIVATE viewaware::solver viewaware::opencv_calib3d doctest::doctest)
target_include_directories(realdata_report PRIVATE "${PROJECT_SOURCE_DIR}/tests" "${PROJECT_SOURCE_DIR}/solver/src")
target_compile_definitions(realdata_report PRIVATE VIEWAWARE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VIEWAWARE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
# The dense-polygon benchmark times ApproximatePolygon itself (a private solver header).
if(TARGET dense_polygon_bench)
  target_include_directories(dense_polygon_bench PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")
endif()
# The synthesis benchmark samples its scaling data from a learnt network (the tests' sampler).
if(TARGET synthesis_bench)
  target_include_directories(synthesis_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
endif()
# The annotation-assistance benchmark loads the demo through the tests' measurement header.
target_include_directories(assist_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
# The annotation-assistance accuracy report (a plain main: demo outlines and vanishing points,
# the real circle grid's f from its lines).
add_executable(assist_report assist_report.cpp)
target_link_libraries(assist_report PRIVATE viewaware::solver viewaware::demo)
target_include_directories(assist_report PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(assist_report PRIVATE VIEWAWARE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
viewaware_warnings(assist_report)
# How many clicks a chair takes in the annotate stage (a plain main that prints them): the
# workbench's stage driven by its script actions, headless, no GL.
if(TARGET viewaware::workbench_app)
  add_executable(annotate_clicks annotate_clicks.cpp)
  target_link_libraries(annotate_clicks PRIVATE viewaware::workbench_app)
  target_include_directories(annotate_clicks PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  viewaware_warnings(annotate_clicks)
endif()
