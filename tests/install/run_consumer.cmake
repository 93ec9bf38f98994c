# The installed torq in use (ctest install.consumer_against_installed_copy): installs the
# build into WORK_DIR/prefix, then
# - builds tests/install/consumer against it with find_package(torq), -O2 and no
#   -march=native, and runs both programs;
# - compiles README.md's library example with g++ -std=c++20 -O2 and the flags the README
#   gives, and runs it; without Eigen's configuration it must not compile;
# - runs the installed torq command and imports the installed Python module.
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${status}): ${command}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O2 -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer -j2)
run(${WORK_DIR}/consumer/readme_example)
run(${WORK_DIR}/consumer/solve_example)

set(readme_command ${CXX_COMPILER} -std=c++20 -O2 -I${prefix}/include -I/usr/include/eigen3
    ${CONSUMER_DIR}/readme_example.cpp -o ${WORK_DIR}/readme_example_gxx
    -L${prefix}/lib -ltorq -lurdfdom_model -lconsole_bridge -ltinyxml2)
run(${readme_command} -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=0)
run(${WORK_DIR}/readme_example_gxx)
# Without Eigen's configuration the program must not compile (it would free torq's matrices
# with the wrong free), and the error must say what to add.
execute_process(COMMAND ${readme_command} RESULT_VARIABLE status ERROR_VARIABLE errors)
if(status EQUAL 0 OR NOT errors MATCHES "torq needs -DEIGEN_MAX_ALIGN_BYTES=16")
  message(FATAL_ERROR "compiled without -DEIGEN_MALLOC_ALREADY_ALIGNED=0 (${status}):\n${errors}")
endif()

run(${prefix}/bin/torq model info iiwa14)
run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
    "import torq, sys; assert torq.__file__.startswith('${prefix}'), torq.__file__; \
print(torq.load_robot('talos').model)")
