# The `viewaware` CLI (solver only) and the `workbench` application (GUI and headless).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp")
add_executable(viewaware ${CLI_SOURCES})
target_include_directories(viewaware PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(viewaware PRIVATE viewaware::solver viewaware::demo CLI11::CLI11)
viewaware_warnings(viewaware)
# Start-up (issue 12, part 2): the CLI links its dependencies statically
# (third_party/cmake/ViewAwareStaticDeps.cmake) into a position-dependent executable, which
# the loader maps without relocating it, and records only the shared libraries it calls.
if(VIEWAWARE_STATIC_DEPS_FOUND)
  set_target_properties(viewaware PROPERTIES VIEWAWARE_STATIC_DEPS ON)
  target_link_options(viewaware PRIVATE -no-pie -Wl,--as-needed -Wl,-O1)
endif()

if(TARGET viewaware::viz)
  file(GLOB APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/app/*.cpp")
  if(APP_SOURCES)
    # The app's code (all but main.cpp) is a library, so tests and benchmarks drive the same
    # UI code path as the executable.
    list(FILTER APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
    add_library(workbench_app STATIC ${APP_SOURCES})
    add_library(viewaware::workbench_app ALIAS workbench_app)
    target_include_directories(workbench_app PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
    target_link_libraries(workbench_app PUBLIC viewaware::viz viewaware::solver viewaware::demo Threads::Threads)
    target_compile_features(workbench_app PUBLIC cxx_std_17)
    # The shipped tour script, compiled in.
    set(TOUR_JSON "${CMAKE_CURRENT_SOURCE_DIR}/tours/tour.json")
    set(TOUR_CPP "${CMAKE_CURRENT_BINARY_DIR}/embedded_tour.cpp")
    add_custom_command(
      OUTPUT "${TOUR_CPP}"
      COMMAND ${CMAKE_COMMAND} -DIN=${TOUR_JSON} -DOUT=${TOUR_CPP}
              -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_tour.cmake"
      DEPENDS "${TOUR_JSON}" "${CMAKE_CURRENT_SOURCE_DIR}/embed_tour.cmake"
      VERBATIM)
    target_sources(workbench_app PRIVATE "${TOUR_CPP}")
    viewaware_warnings(workbench_app)

    # --distortion is parsed by the CLI's code, so both say the same.
    add_executable(workbench "${CMAKE_CURRENT_SOURCE_DIR}/src/app/main.cpp"
                             "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/distortion.cpp")
    target_link_libraries(workbench PRIVATE viewaware::workbench_app CLI11::CLI11)
    viewaware_warnings(workbench)
  endif()
endif()
