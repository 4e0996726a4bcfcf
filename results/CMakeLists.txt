# sweep_results: figures and reports regenerated from the database. Reads the
# database through its own read-only connection; draws with gnuplot at run time.
add_library(sweep_results
  src/results_database.cpp
  src/power_law_fit.cpp
  src/line_fit.cpp
  src/critical_point.cpp
  src/figure_writer.cpp
  src/hysteresis_figures.cpp
  src/ensemble_figures.cpp
  src/run_figures.cpp
  src/snapshot_figure.cpp
  src/slurry_figures.cpp
  src/drum_figures.cpp
  src/depth_profile_figure.cpp
  src/dam_figures.cpp
  src/phase_map_figures.cpp
  src/impulse_figures.cpp
  src/study_record.cpp
  src/study_readme.cpp
  src/study_plot.cpp
  src/trajectory_export.cpp
  src/gsd_file.cpp
  src/output_file.cpp
  src/html_report.cpp
  src/study_server.cpp
)
target_include_directories(sweep_results PUBLIC include)
target_link_libraries(sweep_results
  PUBLIC sweep_orchestrator sweep_engine
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json Threads::Threads)
# `sweep plot --html` renders each study's README with cmark-gfm (Debian libcmark-gfm-dev,
# libcmark-gfm-extensions-dev), which ships no CMake package.
find_path(CMARK_GFM_INCLUDE_DIR cmark-gfm.h REQUIRED)
find_library(CMARK_GFM_LIBRARY cmark-gfm REQUIRED)
find_library(CMARK_GFM_EXTENSIONS_LIBRARY cmark-gfm-extensions REQUIRED)
target_include_directories(sweep_results PRIVATE ${CMARK_GFM_INCLUDE_DIR})
target_link_libraries(sweep_results PRIVATE ${CMARK_GFM_EXTENSIONS_LIBRARY} ${CMARK_GFM_LIBRARY})
# `sweep serve` uses cpp-httplib (Debian libcpp-httplib-dev, a compiled library without a
# CMake package); without it `sweep serve` says so and exits 2.
find_path(HTTPLIB_INCLUDE_DIR httplib.h)
find_library(HTTPLIB_LIBRARY cpp-httplib)
if(HTTPLIB_INCLUDE_DIR AND HTTPLIB_LIBRARY)
  target_include_directories(sweep_results PRIVATE ${HTTPLIB_INCLUDE_DIR})
  target_link_libraries(sweep_results PRIVATE ${HTTPLIB_LIBRARY})
  target_compile_definitions(sweep_results PRIVATE SWEEP_WITH_HTTPLIB=1)
else()
  message(STATUS "cpp-httplib not found: `sweep serve` is not built in")
endif()

