# The Python reader of the database (sweep_results, pure Python): `cmake --install` puts it
# where the system's python3 finds it under the prefix (lib/pythonX.Y/dist-packages on
# Debian: /usr/local/lib/python3.11/dist-packages for the default prefix); `pip install
# ./python` works too.
find_program(SWEEP_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SWEEP_SYSTEM_PYTHON)
  find_program(SWEEP_SYSTEM_PYTHON python3)
endif()
set(python_dir "lib/python3/site-packages")
if(SWEEP_SYSTEM_PYTHON)
  execute_process(
    COMMAND ${SWEEP_SYSTEM_PYTHON} -c
            "import sys, sysconfig; v = sys.version_info; print(f'lib/python{v[0]}.{v[1]}/' + ('dist-packages' if 'dist-packages' in sysconfig.get_paths()['purelib'] or '/usr/lib/python3/dist-packages' in sys.path else 'site-packages'))"
    OUTPUT_VARIABLE python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
  if(failed)
    set(python_dir "lib/python3/site-packages")
  endif()
endif()
set(SWEEP_PYTHON_INSTALL_DIR "${python_dir}" CACHE STRING
    "Where `cmake --install` puts the sweep_results Python package, relative to the prefix")
install(DIRECTORY sweep_results DESTINATION ${SWEEP_PYTHON_INSTALL_DIR}
        PATTERN "__pycache__" EXCLUDE)
