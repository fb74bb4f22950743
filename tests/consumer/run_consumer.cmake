# Installs hrimpact into a fresh prefix, builds the consumer project against it (the first
# example as its program, and a program that includes the umbrella header
# <hrimpact/hrimpact.hpp>) and compares the programs' output with the expected.
#   -DBUILD_DIR=<hrimpact build> -DSOURCE_DIR=<hrimpact source> -DWORK=<scratch folder>
#   -DVERSION=<hrimpact's version>
#   [-DCONSUMER_FLAGS=<flags>]: compile and link flags of the consumer (a sanitized
#   hrimpact's static library needs the sanitizer runtime in the program that links it)
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK}/prefix
    -DEXAMPLE_SOURCE=${SOURCE_DIR}/examples/01_simulate_once.cpp
    "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/umbrella)
if(NOT out STREQUAL "hrimpact ${VERSION}\n")
  message(FATAL_ERROR "umbrella program printed '${out}', expected 'hrimpact ${VERSION}'")
endif()
run(${WORK}/build/consumer)
file(READ ${SOURCE_DIR}/examples/01_simulate_once.out expected)
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "consumer output differs:\n--- got ---\n${out}--- expected ---\n${expected}")
endif()
