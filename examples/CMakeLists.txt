# A ladder of small programs, one idea each. Each prints deterministic numbers; ctest
# diffs the output against the expected file beside it (as SUNDIALS does).
foreach(ex 01_simulate_once 02_sim_data_loop 03_param_file 04_fit 05_sweep 06_assess 07_report
           08_realtime_session)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE hrimpact::hrimpact)
  set_target_properties(${ex} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  if(HRIMPACT_BUILD_TESTS)
    add_test(NAME example_${ex}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${ex}>
              -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/${ex}.out
              -DWORKDIR=${CMAKE_CURRENT_SOURCE_DIR}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
  endif()
endforeach()
