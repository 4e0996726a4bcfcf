# sweep_results: figures and reports regenerated from the database (issue 4). Reads the
# database through its own read-only connection; draws with gnuplot at run time.
add_library(sweep_results
  src/results_database.cpp
  src/power_law_fit.cpp
  src/critical_point.cpp
  src/figure_writer.cpp
  src/hysteresis_figures.cpp
  src/run_figures.cpp
  src/snapshot_figure.cpp
  src/slurry_figures.cpp
  src/phase_map_figures.cpp
  src/impulse_figures.cpp
  src/study_readme.cpp
  src/study_plot.cpp
)
target_include_directories(sweep_results PUBLIC include)
target_link_libraries(sweep_results
  PUBLIC sweep_orchestrator sweep_engine
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json)
