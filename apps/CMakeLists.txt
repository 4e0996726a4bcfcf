add_executable(sweep
  main.cpp
  simulate_command.cpp
  forces_command.cpp
  bench_command.cpp
  crowd_interval_accuracy.cpp
  study_commands.cpp
  plot_command.cpp
  export_command.cpp
  schema_command.cpp
  serve_command.cpp
  argument_suggestions.cpp
)
target_link_libraries(sweep PRIVATE sweep_results sweep_orchestrator sweep_engine CLI11::CLI11 Threads::Threads)
# The executable lands at build/sweep, as the README promises.
set_target_properties(sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `cmake --install build [--prefix P]`: bin/sweep and, where help2man is installed (Debian
# help2man), its man page made from `sweep --help-all` and `sweep --version`.
include(GNUInstallDirs)
install(TARGETS sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(man_page ${PROJECT_BINARY_DIR}/sweep.1)
  add_custom_command(OUTPUT ${man_page}
    COMMAND ${HELP2MAN} --no-info --help-option=--help-all --version-option=--version
            --name "phase-transition studies of dense active crowds (2-D DEM)"
            --output ${man_page} $<TARGET_FILE:sweep>
    DEPENDS sweep
    COMMENT "man page of sweep (help2man)"
    VERBATIM)
  add_custom_target(sweep_man_page ALL DEPENDS ${man_page})
  install(FILES ${man_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: `cmake --install` installs no man page")
endif()
