add_executable(sweep
  main.cpp
  simulate_command.cpp
  forces_command.cpp
  bench_command.cpp
  crowd_interval_accuracy.cpp
  study_commands.cpp
  plot_command.cpp
)
target_link_libraries(sweep PRIVATE sweep_results sweep_orchestrator sweep_engine CLI11::CLI11 Threads::Threads)
# The executable lands at build/sweep, as the README promises.
set_target_properties(sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
