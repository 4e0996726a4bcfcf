add_library(sweep_orchestrator
  src/run_config.cpp
  src/parameter_table.cpp
  src/content_hash.cpp
  src/value_list.cpp
  src/run_graph.cpp
  src/study.cpp
  src/hysteresis_study.cpp
  src/grid_study.cpp
  src/fraction_bisection.cpp
  src/impulse_bisection_study.cpp
  src/study_file.cpp
  src/sqlite_connection.cpp
  src/store.cpp
  src/store_schema.cpp
  src/store_views.cpp
  src/store_runs.cpp
  src/store_crowd_records.cpp
  src/store_slurry_records.cpp
  src/scheduler.cpp
  src/run_result.cpp
  src/thread_pool_dispatcher.cpp
  src/engine_run_executor.cpp
  src/cost_estimate.cpp
  src/progress_display.cpp
  src/stop_signal.cpp
  src/study_runner.cpp
  src/mpi_launch.cpp
)
# The MPI dispatcher and worker ranks (mpi_dispatcher.hpp), or the message saying how to get
# them.
if(MPI_CXX_FOUND)
  target_sources(sweep_orchestrator PRIVATE
    src/mpi_wire.cpp src/mpi_dispatcher.cpp src/mpi_worker.cpp src/mpi_study.cpp)
  target_link_libraries(sweep_orchestrator PRIVATE MPI::MPI_CXX)
else()
  target_sources(sweep_orchestrator PRIVATE src/mpi_unavailable.cpp)
endif()
target_include_directories(sweep_orchestrator PUBLIC include)
target_link_libraries(sweep_orchestrator
  PUBLIC sweep_engine nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 Threads::Threads)
# Part of every run's identity, with engine::kEngineVersion (engine/include/sweep/engine/version.hpp).
target_compile_definitions(sweep_orchestrator PRIVATE SWEEP_VERSION="${PROJECT_VERSION}")
