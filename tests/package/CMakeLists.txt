# The installed CMake package (label package): install into a scratch prefix, build the
# out-of-tree consumer against it, run it on a demo chair (package_test.cmake).
add_test(NAME "package: an out-of-tree project builds against the installed package"
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -DCLI=$<TARGET_FILE:viewaware>
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
set_tests_properties("package: an out-of-tree project builds against the installed package"
  PROPERTIES LABELS package)
