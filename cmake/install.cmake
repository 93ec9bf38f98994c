# Installs torq (cmake --install BUILD [--prefix DIR]): libraries, headers, the command line,
# the Python module and the CMake package torq (find_package(torq)).
include(CMakePackageConfigHelpers)

set(TORQ_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/torq)
# Debian's interpreter looks for modules under PREFIX/lib/python3/dist-packages (/usr/local
# and /usr alike).
set(TORQ_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python module, relative to the prefix")

# The exported names: torq::torq, torq::kkt, torq::ipopt, torq::interior_point,
# torq::solve, torq::io, torq::tasks.
set_target_properties(torq PROPERTIES EXPORT_NAME torq)
set_target_properties(torq_kkt PROPERTIES EXPORT_NAME kkt)
set_target_properties(torq_ipopt PROPERTIES EXPORT_NAME ipopt)
set_target_properties(torq_interior_point PROPERTIES EXPORT_NAME interior_point)
set_target_properties(torq_solve PROPERTIES EXPORT_NAME solve)
set_target_properties(torq_io PROPERTIES EXPORT_NAME io)
set_target_properties(torq_tasks PROPERTIES EXPORT_NAME tasks)
install(TARGETS torq torq_kkt torq_ipopt torq_interior_point torq_solve torq_io torq_tasks
        EXPORT torqTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/torq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS torq_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS torq_python LIBRARY DESTINATION ${TORQ_PYTHON_INSTALL_DIR})
install(FILES ${CMAKE_SOURCE_DIR}/python/torq.pyi DESTINATION ${TORQ_PYTHON_INSTALL_DIR})

install(EXPORT torqTargets NAMESPACE torq:: DESTINATION ${TORQ_INSTALL_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/torqConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/generated/torqConfig.cmake
                              INSTALL_DESTINATION ${TORQ_INSTALL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/torqConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/torqConfig.cmake
              ${CMAKE_BINARY_DIR}/generated/torqConfigVersion.cmake
        DESTINATION ${TORQ_INSTALL_CMAKE_DIR})

# The installed copy in use: installed into the build tree, then a project outside the tree
# (tests/install/consumer) configured, built without -march=native and run against it.
set(TORQ_INSTALL_TEST_DIR ${CMAKE_BINARY_DIR}/install_test)
add_test(NAME install.consumer_against_installed_copy
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${TORQ_INSTALL_TEST_DIR}
                 -DCONSUMER_DIR=${CMAKE_SOURCE_DIR}/tests/install/consumer
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DPYTHON=${Python_EXECUTABLE}
                 -DPYTHON_DIR=${TORQ_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_SOURCE_DIR}/tests/install/run_consumer.cmake)
set_tests_properties(install.consumer_against_installed_copy PROPERTIES TIMEOUT 600)
