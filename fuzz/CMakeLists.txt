# libFuzzer targets for the input parsers. Configure with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DHRIMPACT_FUZZ=ON \
#     -DHRIMPACT_BUILD_TESTS=OFF -DHRIMPACT_BUILD_BENCH=OFF -DHRIMPACT_BUILD_EXAMPLES=OFF
#   ninja -C build-fuzz hrimpact_fuzzers
# or simply `make fuzz` (FUZZ_SECONDS per target, default 60). See docs/robustness.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HRIMPACT_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
endif()

# Coverage instrumentation + ASan/UBSan for the library the fuzzers exercise (the root
# adds address,undefined itself when HRIMPACT_SANITIZE is on).
set(HRIMPACT_FUZZ_SAN -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
target_compile_options(hrimpact PRIVATE ${HRIMPACT_FUZZ_SAN})

add_custom_target(hrimpact_fuzzers)
set(HRIMPACT_FUZZ_TARGETS "" CACHE INTERNAL "")

# fuzz_<name> from fuzz/<name>.cpp, one per input parser.
function(hrimpact_fuzzer name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${HRIMPACT_FUZZ_SAN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${name} PRIVATE hrimpact)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(hrimpact_fuzzers fuzz_${name})
  set(HRIMPACT_FUZZ_TARGETS "${HRIMPACT_FUZZ_TARGETS};${name}" CACHE INTERNAL "")
endfunction()

foreach(target units params iso csv campaign gnuplot profile fmu_state tick merge_part)
  hrimpact_fuzzer(${target})
endforeach()
# merge's part reader lives with the tool (apps/), not in the library.
target_sources(fuzz_merge_part PRIVATE ${PROJECT_SOURCE_DIR}/apps/sweep_parts.cpp)
target_include_directories(fuzz_merge_part PRIVATE ${PROJECT_SOURCE_DIR}/apps)

# The list of built fuzzers, for scripts (make fuzz reads it).
string(REPLACE ";" "\n" _fuzz_list "${HRIMPACT_FUZZ_TARGETS}")
file(WRITE ${CMAKE_BINARY_DIR}/fuzz/targets.txt "${_fuzz_list}\n")
