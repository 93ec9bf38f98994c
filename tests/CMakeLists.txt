find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source layer; test files mirror the source tree.
function(torq_add_test_layer layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(torq_${layer}_tests ${sources} ${ARGN})
  target_include_directories(torq_${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(torq_${layer}_tests PRIVATE torq GTest::gtest GTest::gtest_main)
  target_compile_definitions(torq_${layer}_tests PRIVATE
    TORQ_REFERENCE_ROBOTS_DIR="${TORQ_REFERENCE_ROBOTS_DIR}"
    TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TORQ_CLI="$<TARGET_FILE:torq_cli>")
  # The layer is the tests' label: `ctest -L model` runs one layer (the sanitized build of
  # .ci/run runs some).
  gtest_discover_tests(torq_${layer}_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS ${layer})
endfunction()

file(GLOB TORQ_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(torq_test_support STATIC ${TORQ_TEST_SUPPORT})
target_include_directories(torq_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torq_test_support PUBLIC torq GTest::gtest)

foreach(layer common spatial model algorithms apps transcription solvers tasks viewer simulation)
  torq_add_test_layer(${layer})
  if(TARGET torq_${layer}_tests)
    target_link_libraries(torq_${layer}_tests PRIVATE torq_test_support)
  endif()
endforeach()

# The KKT solver's tests once more as a layer of their own ("kkt") in sanitized builds, for
# `make sanitize`: they need neither Ipopt nor MUMPS, which the solvers' other tests run
# (torq_kkt, the solver's library, is defined with the solvers at the top level).
if(TORQ_SANITIZE)
  add_executable(torq_kkt_tests ${CMAKE_CURRENT_SOURCE_DIR}/solvers/knot_kkt_solver_test.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/solvers/front_ldlt_test.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/solvers/householder_qr_test.cpp)
  # The front factorization's and the QR's headers are the solver's own, under src/.
  target_include_directories(torq_kkt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                    ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(torq_kkt_tests PRIVATE torq_kkt GTest::gtest GTest::gtest_main)
  gtest_discover_tests(torq_kkt_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS kkt)
endif()

# The MuJoCo cross-checks are their own executable: torq's MJCF (through torq_simulation,
# linked at the top level) and, independently of it, MuJoCo's own URDF reader.
find_package(mujoco REQUIRED)
add_executable(torq_mujoco_tests ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/mujoco_cross_check_test.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/urdf_cross_check_test.cpp)
target_link_libraries(torq_mujoco_tests PRIVATE torq_test_support mujoco::mujoco PkgConfig::TINYXML2
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(torq_mujoco_tests PRIVATE TORQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(torq_mujoco_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The knot-structured KKT solver is checked against MUMPS (Debian's sequential build) on the
# matrices of real iterates.
find_library(TORQ_DMUMPS_SEQ_LIBRARY dmumps_seq REQUIRED)
if(TARGET torq_tasks_tests)
  target_include_directories(torq_tasks_tests PRIVATE /usr/include/mumps_seq)
  target_link_libraries(torq_tasks_tests PRIVATE ${TORQ_DMUMPS_SEQ_LIBRARY})
endif()

if(TARGET torq_apps_tests)
  target_link_libraries(torq_apps_tests PRIVATE nlohmann_json::nlohmann_json)
endif()

# The front factorization is private to torq_kkt (src/solvers/kkt/front_ldlt.hpp); its test
# reads the private header.
if(TARGET torq_solvers_tests)
  target_include_directories(torq_solvers_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(torq_solvers_tests PRIVATE torq_kkt)
endif()
