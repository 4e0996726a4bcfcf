add_library(sweep_engine
  src/parameters.cpp
  src/circular_arena.cpp
  src/contact_list.cpp
  src/held_step.cpp
  src/crowd_particles.cpp
  src/cell_grid.cpp
  src/crowd_kernel.cpp
  src/worker_team.cpp
  src/simulation.cpp
  src/observables.cpp
  src/impulse.cpp
  src/state_io.cpp
  src/run_protocol.cpp
  src/grain_contacts.cpp
  src/grain_friction.cpp
  src/slurry_scenarios.cpp
  src/drum_observables.cpp
  src/dam_observables.cpp
  src/slurry_run.cpp
)
target_include_directories(sweep_engine PUBLIC include PRIVATE src)
target_link_libraries(sweep_engine PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)
# The pair loop vectorizes only with OpenMP's simd pragma, sqrt free of errno, and FP ops
# that may be if-converted (no trapping math: the engine never enables FP exceptions).
target_compile_options(sweep_engine PRIVATE -fopenmp-simd -fno-math-errno -fno-trapping-math)
