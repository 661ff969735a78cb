include(GoogleTest)

# Unit tests of the engine, one file per engine source (tests/unit/engine/<name>_test.cpp).
add_executable(engine_unit_tests
  unit/engine/frames_test.cpp
  unit/engine/curves_test.cpp
  unit/engine/muscle_test.cpp
  unit/engine/muscle_path_test.cpp
  unit/engine/orbital_tissue_test.cpp
  unit/engine/statics_test.cpp
  unit/engine/model_io_test.cpp
  unit/engine/innervation_test.cpp
  unit/engine/metabolics_test.cpp)
target_include_directories(engine_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(engine_unit_tests PRIVATE EYESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(engine_unit_tests PRIVATE eyesim_engine nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(engine_unit_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# Validation against published data.
add_executable(validation_tests
  validation/engine_validation_test.cpp
  validation/upat_geometry_test.cpp
  validation/innervation_validation_test.cpp)
target_include_directories(validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(validation_tests PRIVATE eyesim_engine GTest::gtest_main)
gtest_discover_tests(validation_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The `eyesim` executable as a user runs it: exit codes, messages, JSON.
add_executable(cli_tests integration/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE EYESIM_EXE="$<TARGET_FILE:eyesim>" EYESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests eyesim)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
