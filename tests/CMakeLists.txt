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
  engine/worker_team_test.cpp
  engine/random_stream_test.cpp
  engine/observables_test.cpp
  engine/series_statistics_test.cpp
  engine/impulse_test.cpp
  engine/state_io_test.cpp
  engine/file_checks_test.cpp
  engine/run_protocol_test.cpp
  engine/moving_walls_test.cpp
  engine/slurry_test.cpp
  engine/grain_contacts_test.cpp
  engine/slurry_walls_test.cpp
  engine/slurry_two_clocks_test.cpp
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

# Every study file in the repository against the committed JSON Schema, with Debian's
# python3-jsonschema (a pyenv python on PATH may lack it).
find_program(SWEEP_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB study_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/*.json ${CMAKE_CURRENT_SOURCE_DIR}/results/tiny-*.json)
add_test(NAME study_files_match_the_json_schema
  COMMAND ${SWEEP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate_studies.py
          ${PROJECT_SOURCE_DIR}/studies/schema/study.schema.json
          ${PROJECT_SOURCE_DIR}/studies/schema/run-config.schema.json ${study_files})

# `cmake --install` puts sweep (and its man page, with help2man) under a prefix.
if(HELP2MAN)
  set(expect_man ON)
else()
  set(expect_man OFF)
endif()
add_test(NAME install_puts_sweep_and_its_man_page
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-check -DEXPECT_MAN=${expect_man}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)

# The crowd kernel's variants under emulated CPUs (qemu-user): which agree, and the run ids.
add_test(NAME kernel_variants_and_run_ids
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/engine/kernel_variant_test.sh $<TARGET_FILE:sweep>
          ${CMAKE_CURRENT_SOURCE_DIR}/results/tiny-hysteresis.json)
set_tests_properties(kernel_variants_and_run_ids PROPERTIES SKIP_RETURN_CODE 77)
add_subdirectory(reliability)
add_subdirectory(python)

# scripts/steady_state_audit.py re-applies the engine's steady-state rule to the samples of a
# study it runs: the same sample passes first (none spent after the rule could pass).
add_test(NAME steady_state_audit_matches_the_engine
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/steady_state_audit_test.sh $<TARGET_FILE:sweep>
          ${SWEEP_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/steady_state_audit.py)

# The include order of the layers and of the orchestrator's parts, and the file-size bound.
add_test(NAME includes_point_one_way
  COMMAND ${SWEEP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layers.py
          ${PROJECT_SOURCE_DIR})

# `sweep serve` in headless Chromium while `sweep run` writes the study (skipped without
# Chromium).
find_program(SWEEP_CHROMIUM NAMES chromium chromium-browser)
if(NOT SWEEP_CHROMIUM)
  set(SWEEP_CHROMIUM "")
endif()
add_test(NAME serve_pages_in_chromium
  COMMAND ${SWEEP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/serve/serve_test.py
          $<TARGET_FILE:sweep> "${SWEEP_CHROMIUM}")
set_tests_properties(serve_pages_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# Every numeric key's bound in the JSON Schema: a value just outside it is refused by the
# schema and by `sweep`.
add_test(NAME schema_bounds_match_the_engine
  COMMAND ${SWEEP_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/schema_bounds.py
          $<TARGET_FILE:sweep> ${PROJECT_SOURCE_DIR}/studies/schema/study.schema.json)
