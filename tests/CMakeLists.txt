find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary. unit/<dir>/<unit>[_<aspect>]_test.cpp tests src/<dir>/<unit>.* through
# the library; cli/ runs the built tool; fuzz/ replays the fuzz corpora.
add_executable(hrimpact_tests
  cli/bad_input_cases.cpp
  cli/bad_input_test.cpp
  cli/bench_cli_test.cpp
  cli/campaign_cli_test.cpp
  cli/cli_test.cpp
  cli/fit_cli_test.cpp
  cli/fmu_archive_test.cpp
  cli/fmu_motion_test.cpp
  cli/fmu_robot_mass_test.cpp
  cli/hardening_test.cpp
  cli/motion_verdict_cli_test.cpp
  cli/models_property_cli_test.cpp
  cli/report_cli_test.cpp
  cli/robot_mass_cli_test.cpp
  cli/rt_cli_test.cpp
  cli/rt_framing_test.cpp
  cli/safety_cli_test.cpp
  cli/robot_cli_test.cpp
  cli/sweep_cli_test.cpp
  cli/sweep_cluster_test.cpp
  cli/sweep_parts_test.cpp
  cli/sweep_region_test.cpp
  cli/synth_cli_test.cpp
  cli/units_cli_test.cpp
  cli/validate_cli_test.cpp
  cli/verdict_cli_test.cpp
  fuzz/regression_test.cpp
  unit/core/request_test.cpp
  unit/core/simulate_contact_law_test.cpp
  unit/core/simulate_robot_mass_test.cpp
  unit/core/simulate_test.cpp
  unit/data/campaign_test.cpp
  unit/data/csv_test.cpp
  unit/data/params_io_test.cpp
  unit/data/synth_test.cpp
  unit/engine/dopri5_test.cpp
  unit/engine/hybrid_test.cpp
  unit/engine/hybrid_toy_test.cpp
  unit/engine/realtime_input_test.cpp
  unit/engine/realtime_test.cpp
  unit/engine/simulate_batch_test.cpp
  unit/engine/simulate_test.cpp
  unit/engine/sincos_test.cpp
  unit/estimation/criterion_test.cpp
  unit/estimation/fit_summary_test.cpp
  unit/estimation/fit_test.cpp
  unit/estimation/fminsearch_test.cpp
  unit/estimation/identifiability_test.cpp
  unit/estimation/validate_test.cpp
  unit/fmu/fmu_engine_checks_test.cpp
  unit/fmu/fmu_engine_test.cpp
  unit/fmu/fmu_state_test.cpp
  unit/models/human_test.cpp
  unit/models/model_test.cpp
  unit/models/models_test.cpp
  unit/models/motion_test.cpp
  unit/models/params_test.cpp
  unit/models/pmla_test.cpp
  unit/report/plot_test.cpp
  unit/report/report_mass_test.cpp
  unit/report/report_robot_test.cpp
  unit/report/report_test.cpp
  unit/robot/robot_contact_test.cpp
  unit/robot/robot_map_model_test.cpp
  unit/robot/robot_map_test.cpp
  unit/robot/robot_model_test.cpp
  unit/safety/assessment_test.cpp
  unit/safety/iso_test.cpp
  unit/safety/limit_search_test.cpp
  unit/sweep/sweep_axes_test.cpp
  unit/sweep/sweep_result_test.cpp
  unit/sweep/sweep_test.cpp
  unit/util/toml_read_test.cpp
  unit/util/units_test.cpp
  unit/util/file_io_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/sweep_parts.cpp)
# The bad-input battery's cases are data read at start-up: an edited case file rebuilds the
# binary, so that the test list (gtest_discover_tests) follows it.
file(GLOB HRIMPACT_BAD_INPUT_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input/*.toml)
set_source_files_properties(cli/bad_input_cases.cpp PROPERTIES
  OBJECT_DEPENDS "${HRIMPACT_BAD_INPUT_CASES}")
target_include_directories(hrimpact_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/apps
  ${CMAKE_CURRENT_SOURCE_DIR}/support
  ${PROJECT_SOURCE_DIR}/third_party/fmi2)
target_link_libraries(hrimpact_tests PRIVATE hrimpact GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Boost::boost NLopt::nlopt Eigen3::Eigen
  ${HRIMPACT_KDL})
target_compile_definitions(hrimpact_tests PRIVATE
  HRIMPACT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  HRIMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HRIMPACT_CLI="$<TARGET_FILE:hrimpact_cli>")
if(HRIMPACT_WITH_MPI)
  target_compile_definitions(hrimpact_tests PRIVATE HRIMPACT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(hrimpact_tests hrimpact_cli hrimpact_fmu)
gtest_discover_tests(hrimpact_tests DISCOVERY_TIMEOUT 60)

# The source shape rules (docs/architecture.md): clang-format clean, files <= 600 lines,
# functions <= 120 lines.
find_program(HRIMPACT_CLANG_FORMAT clang-format)
if(HRIMPACT_CLANG_FORMAT)
  add_test(NAME lint COMMAND ${HRIMPACT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/lint.py
    --clang-format ${HRIMPACT_CLANG_FORMAT})
else()
  message(WARNING "lint test off: clang-format not found (scripts/install-deps.sh)")
endif()

# The installed package works in a separate project (find_package + hrimpact::hrimpact).
set(HRIMPACT_CONSUMER_FLAGS "")
if(HRIMPACT_SANITIZE)
  set(HRIMPACT_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME installed_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -DVERSION=${PROJECT_VERSION}
          "-DCONSUMER_FLAGS=${HRIMPACT_CONSUMER_FLAGS}"
          -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
set_tests_properties(installed_package_consumer PROPERTIES TIMEOUT 300)

# The browser viewer (docs/viewer.md): built by `make viewer` (emscripten + npm), tested in
# headless Chromium against this build's command-line tool. The fixture brings the page
# up to date first (seconds when nothing changed).
find_program(HRIMPACT_EMXX em++)
find_program(HRIMPACT_NODE node)
find_program(HRIMPACT_NPM npm)
find_program(HRIMPACT_CHROMIUM chromium)
find_program(HRIMPACT_MAKE make)
if(NOT HRIMPACT_SANITIZE AND HRIMPACT_EMXX AND HRIMPACT_NODE AND HRIMPACT_NPM AND HRIMPACT_CHROMIUM
   AND HRIMPACT_MAKE)
  add_test(NAME viewer_build
    COMMAND ${HRIMPACT_MAKE} --no-print-directory -C ${PROJECT_SOURCE_DIR} viewer-page
      BUILD=${CMAKE_BINARY_DIR} HRIMPACT_CLI=$<TARGET_FILE:hrimpact_cli>)
  set_tests_properties(viewer_build PROPERTIES FIXTURES_SETUP viewer_page TIMEOUT 900)
  add_test(NAME viewer_browser
    COMMAND ${HRIMPACT_NODE} ${PROJECT_SOURCE_DIR}/tests/viewer/browser_test.mjs
      ${PROJECT_SOURCE_DIR}/out/viewer/index.html $<TARGET_FILE:hrimpact_cli>
      ${PROJECT_SOURCE_DIR}/out/viewer/screenshot.png)
  set_tests_properties(viewer_browser PROPERTIES FIXTURES_REQUIRED viewer_page TIMEOUT 300
    ENVIRONMENT "HRIMPACT_CHROMIUM=${HRIMPACT_CHROMIUM}")
else()
  message(STATUS "viewer tests off: needs em++, node, npm, chromium (scripts/install-deps.sh)")
endif()
