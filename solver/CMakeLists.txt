# solver: the paper's algorithms. No OpenGL, no ImGui. Public headers expose Eigen, plain
# structs and nlohmann::json; OpenCV and Ceres stay in src/.
file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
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

add_library(solver STATIC ${SOLVER_SOURCES} "${EMBEDDED_SPECS}")
add_library(viewaware::solver ALIAS solver)
target_include_directories(solver PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(solver PUBLIC cxx_std_17)
target_link_libraries(solver
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Ceres::ceres viewaware::opencv)
viewaware_warnings(solver)
