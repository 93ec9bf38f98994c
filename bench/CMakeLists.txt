find_package(benchmark QUIET)
# Google Benchmark micro-benchmarks: every *_bench.cpp but the full-solve and KKT benchmarks.
file(GLOB TORQ_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
list(FILTER TORQ_BENCH_SOURCES EXCLUDE REGEX "/(solve|kkt)_bench\\.cpp$")
if(benchmark_FOUND AND TORQ_BENCH_SOURCES)
  add_executable(torq_bench ${TORQ_BENCH_SOURCES})
  # The transcription benchmarks read the shipped task files.
  target_link_libraries(torq_bench PRIVATE torq_tasks benchmark::benchmark
                                           benchmark::benchmark_main)
  target_compile_definitions(torq_bench PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Full solves of the reference tasks (a plain program: one solve takes seconds to minutes).
# It prints the flags it was built with: the configuration's and the directory's options.
string(TOUPPER "${CMAKE_BUILD_TYPE}" TORQ_BUILD_TYPE_UPPER)
get_directory_property(TORQ_BENCH_COMPILE_OPTIONS COMPILE_OPTIONS)
list(JOIN TORQ_BENCH_COMPILE_OPTIONS " " TORQ_BENCH_COMPILE_OPTIONS)
set(TORQ_BENCH_BUILD_FLAGS ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${TORQ_BUILD_TYPE_UPPER}}
    ${TORQ_BENCH_COMPILE_OPTIONS})
list(JOIN TORQ_BENCH_BUILD_FLAGS " " TORQ_BENCH_BUILD_FLAGS)
set(TORQ_BENCH_BUILD_FLAGS "${CMAKE_BUILD_TYPE}: ${TORQ_BENCH_BUILD_FLAGS}")
add_executable(torq_solve_bench ${CMAKE_CURRENT_SOURCE_DIR}/solve_bench.cpp)
target_link_libraries(torq_solve_bench PRIVATE torq_tasks)
target_compile_definitions(torq_solve_bench PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                    TORQ_BUILD_FLAGS="${TORQ_BENCH_BUILD_FLAGS}")

# torq's KKT solver against MUMPS on the matrices of real iterates (a plain program).
find_library(TORQ_DMUMPS_SEQ dmumps_seq REQUIRED)
add_executable(torq_kkt_bench ${CMAKE_CURRENT_SOURCE_DIR}/kkt_bench.cpp)
target_include_directories(torq_kkt_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests /usr/include/mumps_seq)
target_link_libraries(torq_kkt_bench PRIVATE torq_tasks ${TORQ_DMUMPS_SEQ})
target_compile_definitions(torq_kkt_bench PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                  TORQ_BUILD_FLAGS="${TORQ_BENCH_BUILD_FLAGS}")
