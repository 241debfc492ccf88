# libFuzzer targets, one per reader, built with clang, ASan and UBSan
# (-DVIEWAWARE_BUILD_FUZZERS=ON; tests/fuzz/build.sh configures build-fuzz/ so).
# Each links libFuzzer's main; the corpus of each is tests/fuzz/corpus/<name>/.
set(VIEWAWARE_FUZZ_TARGETS labelme category trace compose model import)
foreach(name ${VIEWAWARE_FUZZ_TARGETS})
  add_executable(fuzz_${name} "${name}_fuzzer.cpp")
  target_link_libraries(fuzz_${name} PRIVATE viewaware::solver)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  viewaware_warnings(fuzz_${name})
endforeach()
# The import target reads the ADE20K parser, private to the solver (solver/src/import/).
target_include_directories(fuzz_import PRIVATE "${PROJECT_SOURCE_DIR}/solver/src")
target_link_libraries(fuzz_import PRIVATE viewaware::opencv)
list(TRANSFORM VIEWAWARE_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_binaries)
add_custom_target(fuzzers)
add_dependencies(fuzzers ${fuzz_binaries})
