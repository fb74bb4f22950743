cmake_minimum_required(VERSION 3.20)
project(hrimpact VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Tests and benchmarks on by default only when this is the top-level project (as fmt does).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(HRIMPACT_TOP ON)
else()
  set(HRIMPACT_TOP OFF)
endif()
option(HRIMPACT_BUILD_TESTS "Build the GoogleTest suite" ${HRIMPACT_TOP})
option(HRIMPACT_BUILD_BENCH "Build the Google Benchmark suite" ${HRIMPACT_TOP})
option(HRIMPACT_BUILD_EXAMPLES "Build the examples" ${HRIMPACT_TOP})
option(HRIMPACT_SANITIZE "Build with ASan + UBSan" OFF)
option(HRIMPACT_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(HRIMPACT_MPI "sweep over MPI ranks (docs/cluster.md), when an MPI is found" ON)
# The Python module (pybind11); not in sanitizer or fuzzer builds, whose runtimes a
# stock interpreter cannot load.
if(HRIMPACT_TOP AND NOT HRIMPACT_SANITIZE AND NOT HRIMPACT_FUZZ)
  set(HRIMPACT_PYTHON_DEFAULT ON)
else()
  set(HRIMPACT_PYTHON_DEFAULT OFF)
endif()
option(HRIMPACT_BUILD_PYTHON "Build the Python module (python/)" ${HRIMPACT_PYTHON_DEFAULT})
set(HRIMPACT_PYTHON /usr/bin/python3 CACHE FILEPATH
  "Interpreter the Python module is built for (Debian's, for its pybind11 and numpy)")

if(HRIMPACT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(NLopt REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# The robot layer (docs/robot.md): Debian's urdfdom (the URDF parser; TinyXML, its XML
# reader, gives the lines), console_bridge (urdfdom's log) and Orocos KDL. Linked by file,
# so that the exported static library names them without a package of theirs to find.
find_library(HRIMPACT_URDFDOM_MODEL urdfdom_model REQUIRED)
find_library(HRIMPACT_CONSOLE_BRIDGE console_bridge REQUIRED)
find_library(HRIMPACT_TINYXML tinyxml REQUIRED)
find_library(HRIMPACT_KDL orocos-kdl REQUIRED)

# The library, by layer (docs/architecture.md). Sources are listed, not globbed, so that
# adding or removing a unit is a visible change to the build.
add_library(hrimpact
  src/core/request.cpp
  src/core/simulate.cpp
  src/core/units.cpp
  src/data/campaign.cpp
  src/data/csv.cpp
  src/data/params_io.cpp
  src/data/profile_csv.cpp
  src/data/synth.cpp
  src/core/realtime.cpp
  src/estimation/criterion.cpp
  src/estimation/fit.cpp
  src/estimation/fminsearch.cpp
  src/estimation/identifiability.cpp
  src/estimation/fit_summary.cpp
  src/estimation/identifiability_text.cpp
  src/estimation/nlopt_methods.cpp
  src/estimation/validate.cpp
  src/fmu/fmu_engine.cpp
  src/fmu/fmu_model.cpp
  src/fmu/fmu_resources.cpp
  src/fmu/fmu_state.cpp
  src/models/human.cpp
  src/models/model.cpp
  src/models/motion.cpp
  src/models/params.cpp
  src/models/pmla.cpp
  src/models/profile.cpp
  src/report/plot.cpp
  src/report/report.cpp
  src/report/report_figures.cpp
  src/report/report_html.cpp
  src/report/report_mass.cpp
  src/report/report_motion.cpp
  src/report/report_robot.cpp
  src/robot/robot_contact.cpp
  src/robot/robot_map.cpp
  src/robot/robot_model.cpp
  src/robot/urdf_tree.cpp
  src/safety/assessment.cpp
  src/safety/iso_data.cpp
  src/safety/iso_formulas.cpp
  src/safety/limit_search.cpp
  src/safety/metrics_json.cpp
  src/safety/run_checks.cpp
  src/sweep/sweep.cpp
  src/sweep/sweep_axes.cpp
  src/sweep/sweep_result.cpp
  src/util/file_io.cpp
  src/util/toml_read.cpp
  src/util/zip_store.cpp)
add_library(hrimpact::hrimpact ALIAS hrimpact)
# The version header is generated from project(VERSION ...), the one place it is set.
configure_file(${PROJECT_SOURCE_DIR}/include/hrimpact/core/version.hpp.in
  ${PROJECT_BINARY_DIR}/include/hrimpact/core/version.hpp @ONLY)
target_include_directories(hrimpact
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(hrimpact PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(hrimpact
  PUBLIC fmt::fmt Threads::Threads
  PRIVATE Boost::boost tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json NLopt::nlopt Eigen3::Eigen
          ${HRIMPACT_URDFDOM_MODEL} ${HRIMPACT_CONSOLE_BRIDGE} ${HRIMPACT_TINYXML} ${HRIMPACT_KDL})
target_compile_definitions(hrimpact PRIVATE HRIMPACT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# Position-independent, so that the FMU's shared library can contain it.
set_target_properties(hrimpact PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The FMU binary: the library behind the FMI 2.0 C API (src/fmi/*.cpp), a shared object
# that exports only the fmi2* functions (docs/fmu.md). `hrimpact fmu` copies it into the
# archive as binaries/linux64/<modelIdentifier>.so.
add_library(hrimpact_fmu MODULE src/fmi/fmi2_lifecycle.cpp src/fmi/fmi2_values.cpp)
set_target_properties(hrimpact_fmu PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(hrimpact_fmu PRIVATE ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR}/src/fmi ${PROJECT_SOURCE_DIR}/third_party/fmi2)
target_compile_options(hrimpact_fmu PRIVATE -Wall -Wextra)
target_link_libraries(hrimpact_fmu PRIVATE hrimpact)
target_link_options(hrimpact_fmu PRIVATE
  -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/fmi/exports.map -Wl,--no-undefined)
set_property(TARGET hrimpact_fmu APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/fmi/exports.map)

# The command-line tool: main, the command table, one file per command, and their flags.
add_executable(hrimpact_cli
  apps/cli_common.cpp
  apps/cmd_bench.cpp
  apps/cmd_fit.cpp
  apps/cmd_fmu.cpp
  apps/cmd_merge.cpp
  apps/cmd_report.cpp
  apps/cmd_robot.cpp
  apps/cmd_rt.cpp
  apps/cmd_safety.cpp
  apps/cmd_simulate.cpp
  apps/cmd_sweep.cpp
  apps/cmd_synth.cpp
  apps/cmd_validate.cpp
  apps/commands.cpp
  apps/fit_json.cpp
  apps/main.cpp
  apps/motion_flags.cpp
  apps/robot_flags.cpp
  apps/rt_timing.cpp
  apps/signals.cpp
  apps/sweep_dist.cpp
  apps/sweep_parts.cpp)
set_target_properties(hrimpact_cli PROPERTIES OUTPUT_NAME hrimpact)
target_include_directories(hrimpact_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/src)
target_compile_options(hrimpact_cli PRIVATE -Wall -Wextra)
target_link_libraries(hrimpact_cli PRIVATE hrimpact CLI11::CLI11 nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus)
target_compile_definitions(hrimpact_cli PRIVATE HRIMPACT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(GNUInstallDirs)
# `hrimpact fmu` finds the FMU binary beside itself (build tree) or installed here.
target_compile_definitions(hrimpact_cli PRIVATE
  HRIMPACT_FMU_LIBDIR="${CMAKE_INSTALL_FULL_LIBDIR}/hrimpact")
add_dependencies(hrimpact_cli hrimpact_fmu)
# MPI for `sweep` across ranks (its C API, from C++; only the CLI links it, not the library).
# The C API only: mpi.h leaves out the deprecated C++ bindings (the two definitions) and the
# linker drops their library (--as-needed), which would otherwise be loaded and its static
# constructors run at every start of the tool.
set(HRIMPACT_WITH_MPI OFF)
if(HRIMPACT_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(HRIMPACT_WITH_MPI ON)
    target_link_libraries(hrimpact_cli PRIVATE MPI::MPI_CXX)
    target_compile_definitions(hrimpact_cli PRIVATE HRIMPACT_WITH_MPI=1 OMPI_SKIP_MPICXX=1
                                                    MPICH_SKIP_MPICXX=1)
    target_link_options(hrimpact_cli PRIVATE LINKER:--as-needed)
  endif()
endif()
message(STATUS "hrimpact: MPI sweeps ${HRIMPACT_WITH_MPI}")

if(HRIMPACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HRIMPACT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HRIMPACT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HRIMPACT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(HRIMPACT_BUILD_PYTHON)
  # The static library is linked into a shared module. No semantic interposition: the
  # library's calls stay direct and inlinable, as in the executables.
  set_target_properties(hrimpact PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(hrimpact PRIVATE -fno-semantic-interposition)
  add_subdirectory(python)
endif()

# Install + export hrimpact::hrimpact.
include(GNUInstallDirs)
install(TARGETS hrimpact EXPORT hrimpactTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hrimpact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hrimpact_fmu LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hrimpact)
install(DIRECTORY include/hrimpact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
# Generated into the build tree's include/hrimpact/core/, installed to the same place:
# the public headers include it as "hrimpact/core/version.hpp".
install(FILES ${PROJECT_BINARY_DIR}/include/hrimpact/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrimpact/core)
install(FILES data/iso15066.toml DESTINATION ${CMAKE_INSTALL_DATADIR}/hrimpact)
install(FILES data/robots/ur5e.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/hrimpact/robots)
install(EXPORT hrimpactTargets NAMESPACE hrimpact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrimpact)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hrimpactConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hrimpactConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrimpact)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hrimpactConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hrimpactConfig.cmake ${CMAKE_BINARY_DIR}/hrimpactConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrimpact)
