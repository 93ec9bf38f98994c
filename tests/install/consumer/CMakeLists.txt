# A project outside torq's tree that uses an installed torq as a C++ user would:
# find_package(torq) and its imported targets. Built by tests/install/run_consumer.cmake.
cmake_minimum_required(VERSION 3.22)
project(torq_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(torq 0.1 REQUIRED)
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE torq::torq)
add_executable(solve_example solve_example.cpp)
target_link_libraries(solve_example PRIVATE torq::tasks)
