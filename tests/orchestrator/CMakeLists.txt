# Orchestrator tests: study files, expansion, bisection, store, scheduler, and the `sweep
# run/status/query` command lines end to end (these run the built binary).
sweep_test_binary(orchestrator_tests
  value_list_test.cpp
  slurry_config_test.cpp
  parameter_table_test.cpp
  run_control_table_test.cpp
  slurry_store_test.cpp
  study_expansion_test.cpp
  study_errors_test.cpp
  fraction_bisection_test.cpp
  cost_estimate_test.cpp
  schedule_estimate_test.cpp
  thread_shares_test.cpp
  store_test.cpp
  store_schema_test.cpp
  scheduler_test.cpp
  impulse_base_test.cpp
  refinement_test.cpp
  engine_runs_test.cpp
  study_cli_test.cpp
  command_line_test.cpp
  json_schema_test.cpp
  status_json_test.cpp
  reliability_test.cpp
  mpi_run_test.cpp
)
target_link_libraries(orchestrator_tests PRIVATE sweep_orchestrator SQLite::SQLite3)
# The MPI tests start `mpirun`; without MPI they are skipped.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(orchestrator_tests PRIVATE SWEEP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(orchestrator_tests PRIVATE SWEEP_MPIEXEC="")
endif()
add_dependencies(orchestrator_tests sweep)
