# A project outside this tree that uses the installed package, as another project would:
#   cmake -S consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
project(viewaware_consumer LANGUAGES C CXX)
find_package(viewaware 0.1 REQUIRED)
message(STATUS "viewaware_VERSION=${viewaware_VERSION}")
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE viewaware::solver viewaware::viz)
