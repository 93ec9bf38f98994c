# Robustness of the readers (issue 16): the readers of every input file as functions of a
# text (reader_harness), seeded mutations of the shipped files (input_mutator, also used by
# tests/apps/command_line_mutation_test.cpp), the deterministic mutation tests in ctest, and
# with TORQ_FUZZ the libFuzzer targets.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(torq_input_mutator STATIC input_mutator.cpp)
target_include_directories(torq_input_mutator PUBLIC ${CMAKE_SOURCE_DIR}/tests)
if(TARGET torq_apps_tests)
  target_link_libraries(torq_apps_tests PRIVATE torq_input_mutator)
endif()

add_library(torq_reader_harness STATIC reader_harness.cpp ${CMAKE_SOURCE_DIR}/apps/torq/eval_state.cpp
            ${CMAKE_SOURCE_DIR}/apps/torq/model_eval.cpp)
target_include_directories(torq_reader_harness PUBLIC ${CMAKE_SOURCE_DIR}/apps/torq)
target_link_libraries(torq_reader_harness PUBLIC torq torq_io torq_tasks torq_input_mutator)

file(GLOB TORQ_FUZZ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(torq_fuzz_tests ${TORQ_FUZZ_TEST_SOURCES})
target_link_libraries(torq_fuzz_tests PRIVATE torq_reader_harness GTest::gtest GTest::gtest_main)
# The command line's mutation test runs the torq binary: it is one of the apps tests.
target_compile_definitions(torq_fuzz_tests PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(torq_fuzz_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS fuzz TIMEOUT 600)

# libFuzzer, one target per reader: torq_fuzz_urdf CORPUS_DIR (README, "Fuzzing"), and
# torq_fuzz_seeds, which writes the corpora's first files.
if(TORQ_FUZZ)
  add_executable(torq_fuzz_seeds fuzz_seeds.cpp)
  target_compile_definitions(torq_fuzz_seeds PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(torq_fuzz_seeds PRIVATE torq_reader_harness)
  foreach(reader urdf srdf task state solution)
    add_executable(torq_fuzz_${reader} reader_fuzzer.cpp)
    target_compile_definitions(torq_fuzz_${reader} PRIVATE TORQ_FUZZ_READER="${reader}"
                               TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_compile_options(torq_fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_options(torq_fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(torq_fuzz_${reader} PRIVATE torq_reader_harness)
  endforeach()
endif()
