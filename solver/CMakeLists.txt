# solver: the paper's algorithms. No OpenGL, no ImGui. Public headers expose Eigen, plain
# structs and nlohmann::json; OpenCV and Ceres stay in src/.
#
# src/ has one folder per stage, in the order data flows:
#   core/         LabelMe, category specs, the scene model (§3.1), images, geometry, cameras
#   import/       part annotations of public datasets (Pascal-Part, ADE20K, mask folders) as
#                 frameless LabelMe files
#   assist/       annotation assistance on a photo: GrabCut part outlines, line segments
#                 grouped by vanishing point
#   trace/        observers, traces, the instrumented Ceres problem
#   calibration/  coordinate-frame calibration (App. A.1)
#   proxies/      initial and structure-aware cuboids (§3.2)
#   compose/      slots, 3D conjoin, warps, BFS 2D conjoin, layering (§3.3)
#   synthesis/    features, Bayesian network, MAP-EM, BIC structure search, enumeration (§4)
#   demo/         the built-in demo generator and the evaluation against its truth: a target
#                 of its own (viewaware::demo), so the solver library does not carry it
# Private headers are included by their folder ("core/hexagon.h"); public ones as
# "viewaware/<stage>.h".
set(SOLVER_STAGES core import assist trace calibration proxies compose synthesis)
set(SOLVER_SOURCES "")
foreach(stage ${SOLVER_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp")
  list(APPEND SOLVER_SOURCES ${stage_sources})
endforeach()
file(GLOB CATEGORY_SPECS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/data/categories/*.json")

# The built-in category specs are compiled in, so the binaries need no data folder.
set(EMBEDDED_SPECS "${CMAKE_CURRENT_BINARY_DIR}/builtin_categories.cpp")
add_custom_command(
  OUTPUT "${EMBEDDED_SPECS}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_SPECS} -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_specs.cmake"
          ${CATEGORY_SPECS}
  DEPENDS ${CATEGORY_SPECS} "${CMAKE_CURRENT_SOURCE_DIR}/embed_specs.cmake"
  COMMENT "Embedding the built-in category specs"
  VERBATIM)

# The built-in import maps (part names of public datasets onto the categories' types), alike.
file(GLOB IMPORT_MAPS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/data/import_maps/*.json")
set(EMBEDDED_MAPS "${CMAKE_CURRENT_BINARY_DIR}/builtin_import_maps.cpp")
add_custom_command(
  OUTPUT "${EMBEDDED_MAPS}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_MAPS} -DFUNCTION=BuiltinImportMapSources
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_specs.cmake" ${IMPORT_MAPS}
  DEPENDS ${IMPORT_MAPS} "${CMAKE_CURRENT_SOURCE_DIR}/embed_specs.cmake"
  COMMENT "Embedding the built-in import maps"
  VERBATIM)

add_library(solver STATIC ${SOLVER_SOURCES} "${EMBEDDED_SPECS}" "${EMBEDDED_MAPS}")
add_library(viewaware::solver ALIAS solver)
target_include_directories(solver PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(solver PUBLIC cxx_std_17)
target_link_libraries(solver
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Ceres::ceres viewaware::opencv viewaware::matio)
viewaware_warnings(solver)

# The demo generator (procedural models, rasteriser, annotator) and the evaluation against
# its truth. Links the solver; the evaluation also reads the proxies' private helpers.
file(GLOB DEMO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/demo/*.cpp")
add_library(demo STATIC ${DEMO_SOURCES})
add_library(viewaware::demo ALIAS demo)
target_include_directories(demo PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(demo PUBLIC solver PRIVATE viewaware::opencv)
viewaware_warnings(demo)

# Install and export (cmake --install; viewawareConfig.cmake, third_party/cmake/
# ViewAwareInstall.cmake): libsolver.a and libdemo.a as viewaware::solver and viewaware::demo,
# the public headers. In the build tree the include folder is the source one.
set_target_properties(solver PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>;$<INSTALL_INTERFACE:include>")
install(TARGETS solver demo EXPORT viewawareTargets ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
