# The Python module `hrimpact` (pybind11): a thin skin over the library.
#
# The module is built for Debian's interpreter (HRIMPACT_PYTHON, default /usr/bin/python3),
# because Debian's pybind11 and numpy are packaged for it; a pyenv/conda python3 that is
# first on PATH would otherwise be picked and the module would not import.
# The importable package is assembled in ${CMAKE_BINARY_DIR}/python/hrimpact
# (PYTHONPATH=build/python), and `pip install --no-build-isolation .` installs it.
set(Python_EXECUTABLE ${HRIMPACT_PYTHON})
set(PYTHON_EXECUTABLE ${HRIMPACT_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(HRIMPACT_PY_PACKAGE ${CMAKE_BINARY_DIR}/python/hrimpact)
# Keyword arguments become the library's typed requests (MotionSpec, ScenarioSpec,
# SweepPlan) here; nothing of the command-line tool is compiled in.
pybind11_add_module(hrimpact_python MODULE
  src/args.cpp src/assess.cpp src/campaign.cpp src/common.cpp src/fit.cpp src/module.cpp
  src/motion.cpp src/realtime.cpp src/robot.cpp src/safety.cpp src/simulate.cpp
  src/simulate_bind.cpp src/sweep.cpp)
set_target_properties(hrimpact_python PROPERTIES
  OUTPUT_NAME _hrimpact
  LIBRARY_OUTPUT_DIRECTORY ${HRIMPACT_PY_PACKAGE})
target_include_directories(hrimpact_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(hrimpact_python PRIVATE -Wall -Wextra)
target_link_libraries(hrimpact_python PRIVATE hrimpact nlohmann_json::nlohmann_json)

# The pure-Python part and the bundled data, copied beside the compiled module.
set(HRIMPACT_PY_FILES __init__.py __init__.pyi iso.py iso.pyi py.typed robot.py robot.pyi)
list(TRANSFORM HRIMPACT_PY_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/hrimpact/)
set(HRIMPACT_PY_COPIES)
foreach(f ${HRIMPACT_PY_FILES} ${PROJECT_SOURCE_DIR}/data/iso15066.toml)
  get_filename_component(name ${f} NAME)
  set(dst ${HRIMPACT_PY_PACKAGE}/${name})
  if(name STREQUAL "iso15066.toml")
    set(dst ${HRIMPACT_PY_PACKAGE}/data/${name})
  endif()
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${dst}
    DEPENDS ${f} VERBATIM)
  list(APPEND HRIMPACT_PY_COPIES ${dst})
endforeach()
add_custom_target(hrimpact_python_files ALL DEPENDS ${HRIMPACT_PY_COPIES})
add_dependencies(hrimpact_python hrimpact_python_files)

if(HRIMPACT_BUILD_TESTS)
  # The suite runs against the package installed into a fresh virtual environment the
  # documented way (offline, Debian's setuptools), so the install path is tested too.
  add_test(NAME python_pytest
    COMMAND ${CMAKE_COMMAND} -E env
      HRIMPACT_CLI=$<TARGET_FILE:hrimpact_cli>
      HRIMPACT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      HRIMPACT_BUILD_DIR=${CMAKE_BINARY_DIR}
      ${PROJECT_SOURCE_DIR}/scripts/python-test.sh ${HRIMPACT_PYTHON} ${CMAKE_BINARY_DIR}/python-venv)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
