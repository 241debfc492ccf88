# viz: render contexts (glfw, osmesa, egl), renderers, plot widgets, capture and compare.
# GL calls and GL headers live only in src/.

file(GLOB VIZ_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
if(NOT VIZ_SOURCES)
  return()
endif()
add_library(viz STATIC ${VIZ_SOURCES})
add_library(viewaware::viz ALIAS viz)
target_include_directories(viz PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                               PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(viz PUBLIC cxx_std_17)
target_link_libraries(viz
  PUBLIC viewaware::solver viewaware::imgui
  PRIVATE viewaware::glad glm::glm PkgConfig::OSMESA PkgConfig::EGL glfw)
viewaware_warnings(viz)

# Install and export (see solver/CMakeLists.txt): libviz.a as viewaware::viz, its headers.
set_target_properties(viz PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>;$<INSTALL_INTERFACE:include>")
install(TARGETS viz EXPORT viewawareTargets ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
