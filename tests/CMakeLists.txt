include(GoogleTest)

# One test binary per library; tests find the built `sweep` through SWEEP_BINARY.
function(sweep_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE SWEEP_BINARY="$<TARGET_FILE:sweep>"
                                             SWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

sweep_test_binary(engine_tests
  engine/fast_exp_test.cpp
  engine/reference_forces.cpp
  engine/force_law_test.cpp
  engine/parameters_test.cpp
  engine/integration_test.cpp
  engine/two_clocks_test.cpp
  engine/observables_test.cpp
  engine/impulse_test.cpp
  engine/state_io_test.cpp
  engine/file_checks_test.cpp
  engine/run_protocol_test.cpp
  engine/moving_walls_test.cpp
  engine/slurry_test.cpp
)
target_link_libraries(engine_tests PRIVATE sweep_engine)
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
add_dependencies(engine_tests sweep)

sweep_test_binary(cli_tests cli/cli_test.cpp engine/reference_forces.cpp)
target_link_libraries(cli_tests PRIVATE sweep_engine nlohmann_json::nlohmann_json)
add_dependencies(cli_tests sweep)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/orchestrator/CMakeLists.txt)
  add_subdirectory(orchestrator)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/results/CMakeLists.txt)
  add_subdirectory(results)
endif()

add_subdirectory(reliability)
