# viz: render contexts (glfw, osmesa, egl), renderers, plot widgets, capture and compare.
# GL calls and GL headers live only in src/.

# The backends' headers ship in /usr/include/imgui/backends, not beside their sources in the
# documentation folder: add that folder to the imgui target until third_party/ does it.
if(TARGET viewaware_imgui AND EXISTS /usr/include/imgui/backends)
  target_include_directories(viewaware_imgui SYSTEM PUBLIC /usr/include/imgui/backends)
endif()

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
