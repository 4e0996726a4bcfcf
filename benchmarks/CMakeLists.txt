# Microbenchmarks of the engine's inner loops against stripped loops of the same work
# (docs/performance.md). Built with the project, not run by ctest: they time, they do not
# test.
add_executable(contact_step_bench contact_step_bench.cpp)
target_link_libraries(contact_step_bench PRIVATE sweep_engine Threads::Threads)
# The engine's internal headers: the benchmark times its kernels on their own.
target_include_directories(contact_step_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_options(contact_step_bench PRIVATE -fopenmp-simd -fno-math-errno
                                                  -fno-trapping-math)
