# `cmake --install` into a scratch prefix: bin/sweep runs, and the man page (when help2man
# made one) documents the subcommands.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DEXPECT_MAN=ON|OFF -P check_install.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE failed OUTPUT_QUIET)
if(failed)
  message(FATAL_ERROR "cmake --install failed")
endif()
execute_process(COMMAND "${PREFIX}/bin/sweep" --version RESULT_VARIABLE failed OUTPUT_VARIABLE version)
if(failed OR NOT version MATCHES "^sweep ")
  message(FATAL_ERROR "${PREFIX}/bin/sweep --version: ${version}")
endif()
if(EXPECT_MAN)
  set(page "${PREFIX}/share/man/man1/sweep.1")
  if(NOT EXISTS "${page}")
    message(FATAL_ERROR "no man page at ${page}")
  endif()
  file(READ "${page}" text)
  # help2man writes each "-" of an option as "\\-".
  foreach(part "\\.TH SWEEP" "sweep run" "dry\\\\-run" "export" "\\\\-\\\\-frames")
    if(NOT text MATCHES "${part}")
      message(FATAL_ERROR "${page} lacks '${part}'")
    endif()
  endforeach()
endif()
file(REMOVE_RECURSE "${PREFIX}")
