# Results tests: the pure math (power-law fit, critical points), the figure writer, each
# figure's query on a database made by real quick studies (built once with the built `sweep
# run` on tiny-*.json, kept in the build folder), and `sweep plot` end to end.
sweep_test_binary(results_tests
  power_law_fit_test.cpp
  line_fit_test.cpp
  results_database_test.cpp
  critical_point_test.cpp
  figure_writer_test.cpp
  figure_queries_test.cpp
  plot_command_test.cpp
  slurry_figures_test.cpp
  slurry_seeds_test.cpp
  hysteresis_figures_test.cpp
  run_figures_test.cpp
  ensemble_test.cpp
  export_test.cpp
  gsd_file_test.cpp
  units_table_test.cpp
  html_report_test.cpp
)
target_link_libraries(results_tests PRIVATE sweep_results sweep_orchestrator)
target_include_directories(results_tests PRIVATE ${PROJECT_SOURCE_DIR}/results/src)
target_compile_definitions(results_tests PRIVATE
  SWEEP_RESULTS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SWEEP_QUICK_DB_CACHE="${CMAKE_CURRENT_BINARY_DIR}/quick-studies.db")
add_dependencies(results_tests sweep)
