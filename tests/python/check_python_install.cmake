# The Python package installed two ways, each then imported from where it landed:
# `cmake --install` into a scratch prefix, and `pip install` of a copy of python/ (offline:
# --no-build-isolation --no-index uses the system's setuptools; the copy keeps pip's build
# files out of the source tree).
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DSCRATCH=... -DPYTHON=... -P check_python_install.cmake
file(REMOVE_RECURSE "${SCRATCH}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${SCRATCH}/prefix"
                RESULT_VARIABLE failed OUTPUT_QUIET)
if(failed)
  message(FATAL_ERROR "cmake --install failed")
endif()
file(GLOB_RECURSE inits "${SCRATCH}/prefix/__init__.py")
list(FILTER inits INCLUDE REGEX "/sweep_results/__init__\\.py$")
set(installed ${inits})
list(LENGTH installed count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "cmake --install put ${count} sweep_results packages under ${SCRATCH}/prefix")
endif()
get_filename_component(package "${installed}" DIRECTORY)
get_filename_component(site "${package}" DIRECTORY)
set(import "import sweep_results, sys; print(sweep_results.__file__); assert sweep_results.__file__.startswith(sys.argv[1])")
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -c "${import}" "${site}"
                WORKING_DIRECTORY "${SCRATCH}" RESULT_VARIABLE failed OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(failed)
  message(FATAL_ERROR "the installed package does not import from ${site}: ${out} ${err}")
endif()

execute_process(COMMAND ${PYTHON} -c "import pip, setuptools" RESULT_VARIABLE no_pip
                OUTPUT_QUIET ERROR_QUIET)
if(no_pip)
  message(STATUS "pip or setuptools missing (apt-get install python3-pip python3-setuptools): pip install not checked")
else()
  file(COPY "${SOURCE_DIR}/python/" DESTINATION "${SCRATCH}/source" PATTERN "__pycache__" EXCLUDE
       PATTERN "build" EXCLUDE PATTERN "*.egg-info" EXCLUDE)
  execute_process(COMMAND ${PYTHON} -m pip install --quiet --no-build-isolation --no-deps
                          --no-index --target "${SCRATCH}/pip" "${SCRATCH}/source"
                  RESULT_VARIABLE failed OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(failed)
    message(FATAL_ERROR "pip install ./python failed: ${out} ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${SCRATCH}/pip
                          PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c "${import}" "${SCRATCH}/pip"
                  WORKING_DIRECTORY "${SCRATCH}" RESULT_VARIABLE failed OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(failed)
    message(FATAL_ERROR "the pip-installed package does not import: ${out} ${err}")
  endif()
endif()
file(REMOVE_RECURSE "${SCRATCH}")
