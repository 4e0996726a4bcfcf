# The Python reader (python/sweep_results) and the example script, with Debian's python3
# (python3-numpy; python3-pandas and python3-matplotlib when installed): a database made
# by the built `sweep`, read back; and the package installed by `cmake --install` and by
# `pip install ./python` (offline).
find_program(SWEEP_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SWEEP_TEST_PYTHON)
  find_program(SWEEP_TEST_PYTHON python3)
endif()
add_test(NAME python_reader_and_example
  COMMAND ${CMAKE_COMMAND} -E env SWEEP_BINARY=$<TARGET_FILE:sweep>
          SWEEP_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONPATH=${PROJECT_SOURCE_DIR}/python
          PYTHONDONTWRITEBYTECODE=1
          ${SWEEP_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_results.py)
set_tests_properties(python_reader_and_example PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME python_package_installs
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/install-check -DPYTHON=${SWEEP_TEST_PYTHON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_python_install.cmake)
