cmake_minimum_required(VERSION 3.22)
project(torq VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TORQ_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(TORQ_WERROR "Treat warnings as errors" OFF)
option(TORQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TORQ_FUZZ "Build the libFuzzer targets of the readers (clang; implies TORQ_SANITIZE)" OFF)
set(TORQ_REFERENCE_ROBOTS_DIR "${CMAKE_SOURCE_DIR}/../shared/robots" CACHE PATH
    "Reference URDF/SRDF files the bundled models are generated from (optional)")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# GCC 12 reports false maybe-uninitialized and array-bounds warnings inside Eigen's AVX-512
# kernels (whole-register loads it has proven unreachable for 3- and 6-vectors); clang, which
# builds the fuzz targets, has no maybe-uninitialized warning to silence.
add_compile_options(-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
                    -Wno-array-bounds)
if(TORQ_WERROR)
  add_compile_options(-Werror)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(TORQ_NATIVE)
  add_compile_options(-march=native)
endif()
# Every library is also linked into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Sanitized builds (a build folder of their own, as .ci/run makes one): every error is fatal,
# so that a test cannot pass with a report in its log. -O1 keeps the build and the tests
# quick enough for CI while the reports still show every frame.
if(TORQ_SANITIZE OR TORQ_FUZZ)
  set(TORQ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # GCC 12 at -O1 with the sanitizers reports its own AVX-512 headers' undefined operands
  # (`__m512d __Y = __Y;`, deliberate there) as uninitialized.
  add_compile_options(${TORQ_SANITIZERS} -O1 -g -Wno-uninitialized)
  add_link_options(${TORQ_SANITIZERS})
endif()
if(TORQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TORQ_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback for libFuzzer in every object; the fuzzer targets add its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

# --- bundled robot models, embedded in the library so a robot name works anywhere -----
file(GLOB TORQ_MODEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*/*.urdf
     ${CMAKE_SOURCE_DIR}/models/*/*.srdf)
set(TORQ_EMBEDDED_MODELS_CPP ${CMAKE_BINARY_DIR}/generated/embedded_model_files.cpp)
add_custom_command(
  OUTPUT ${TORQ_EMBEDDED_MODELS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TORQ_EMBEDDED_MODELS_CPP}
          -DMODELS_DIR=${CMAKE_SOURCE_DIR}/models -P ${CMAKE_SOURCE_DIR}/cmake/embed_models.cmake
  DEPENDS ${TORQ_MODEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_models.cmake
  COMMENT "Embedding bundled robot models")

# --- the library --------------------------------------------------------------------------
file(GLOB_RECURSE TORQ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(torq ${TORQ_SOURCES} ${TORQ_EMBEDDED_MODELS_CPP})
target_include_directories(torq PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# torq's ABI must not depend on the instruction set it was compiled for. With -march=native
# (AVX, AVX-512) Eigen aligns fixed-size members to 32 or 64 bytes, and allocates dynamic
# matrices with its own aligned malloc, whose blocks only its own free can release; a program
# compiled without it took plain free() for them ("double free or corruption" when a Data went
# out of scope). So torq and everything that links it cap the alignment at SSE's 16 bytes
# (Eigen's documented remedy for mixing SIMD flags) and always take Eigen's own aligned
# malloc and free, whose blocks any build can release. The vector instructions stay.
# include/torq/spatial/types.hpp refuses to compile without these definitions.
target_compile_definitions(torq PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
# The dual-number Hessians run the dynamics over Dual<8> scalars: routines so large that
# GCC's default inlining limits leave Eigen's 3-vector expressions over duals (cross
# products, 3 x 3 products) out of line, each a round trip of 240 bytes through memory.
# Raised for this one file (it compiles in about 35 s instead of 25): the ANYmal's ID
# Hessian 71-85 -> 38-43 us, TALOS's 171-354 -> 136-138 us (README, "Speed").
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(
    ${CMAKE_SOURCE_DIR}/src/algorithms/second_order_derivatives.cpp
    PROPERTIES COMPILE_OPTIONS
               "--param=inline-unit-growth=1000;--param=large-function-growth=1000;--param=max-inline-insns-single=1000;--param=max-inline-insns-auto=200")
endif()
# Threads: the transcription evaluates its knots in parallel (common/worker_pool.hpp).
find_package(Threads REQUIRED)
target_link_libraries(torq PUBLIC Eigen3::Eigen Threads::Threads PRIVATE urdfdom::urdfdom_model
                                  PkgConfig::TINYXML2)

# --- command line -------------------------------------------------------------------------
file(GLOB TORQ_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/torq/*.cpp)
add_executable(torq_cli ${TORQ_APP_SOURCES})
set_target_properties(torq_cli PROPERTIES OUTPUT_NAME torq)
target_compile_definitions(torq_cli PRIVATE TORQ_VERSION="${PROJECT_VERSION}")
target_link_libraries(torq_cli PRIVATE torq nlohmann_json::nlohmann_json)

# --- tools --------------------------------------------------------------------------------
if(EXISTS ${CMAKE_SOURCE_DIR}/tools/make_models/main.cpp)
  add_executable(torq_make_models ${CMAKE_SOURCE_DIR}/tools/make_models/main.cpp)
  target_link_libraries(torq_make_models PRIVATE PkgConfig::TINYXML2)
endif()

# --- tests and benchmarks -----------------------------------------------------------------
enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)

# --- transcription and the Ipopt adapter (issue 4) ----------------------------------------
# The transcription (src/transcription) is part of `torq` and needs nothing new. The Ipopt
# adapter (src/solvers) is the only code that includes Ipopt's headers: it is taken out of
# `torq` (whose glob collects every source) and built as `torq_ipopt`, so that the core
# library does not depend on Ipopt.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
get_target_property(TORQ_CORE_SOURCES torq SOURCES)
list(FILTER TORQ_CORE_SOURCES EXCLUDE REGEX "${CMAKE_SOURCE_DIR}/src/(solvers|tasks|viewer|io|simulation)/")
set_property(TARGET torq PROPERTY SOURCES ${TORQ_CORE_SOURCES})
# The knot-structured KKT solver (src/solvers/kkt) needs Eigen only: its own library, which
# the Ipopt adapter offers to Ipopt as a linear solver.
file(GLOB_RECURSE TORQ_KKT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/solvers/kkt/*.cpp)
add_library(torq_kkt ${TORQ_KKT_SOURCES})
target_link_libraries(torq_kkt PUBLIC torq)
file(GLOB_RECURSE TORQ_IPOPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/solvers/ipopt/*.cpp)
add_library(torq_ipopt ${TORQ_IPOPT_SOURCES})
target_link_libraries(torq_ipopt PUBLIC torq torq_kkt PRIVATE PkgConfig::IPOPT)
# torq's own interior-point method, on the KKT solver: no Ipopt, no MUMPS.
file(GLOB_RECURSE TORQ_INTERIOR_POINT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/solvers/interior_point/*.cpp)
add_library(torq_interior_point ${TORQ_INTERIOR_POINT_SOURCES})
target_link_libraries(torq_interior_point PUBLIC torq torq_kkt)
# One entry for a solve with either backend (solvers/solve.hpp): the only library that
# links both.
add_library(torq_solve ${CMAKE_SOURCE_DIR}/src/solvers/solve.cpp)
target_link_libraries(torq_solve PUBLIC torq_ipopt torq_interior_point)
if(TARGET torq_solvers_tests)
  target_link_libraries(torq_solvers_tests PRIVATE torq_solve)
endif()
# --- end of transcription and the Ipopt adapter --------------------------------------------

# --- solution files (torq/io) ------------------------------------------------------------
# Reading and writing solution files (and the JSON helpers behind them) for the command
# line, the simulator and bindings; nlohmann_json is header-only.
file(GLOB_RECURSE TORQ_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/io/*.cpp)
add_library(torq_io ${TORQ_IO_SOURCES})
target_link_libraries(torq_io PUBLIC torq nlohmann_json::nlohmann_json)
target_link_libraries(torq_cli PRIVATE torq_io)

# --- the simulator (torq simulate) ------------------------------------------------------
# src/simulation is the only code that includes MuJoCo's headers (Debian libmujoco-dev):
# torq_simulation writes an MJCF from torq's Model and plays plans back in it; the core
# library never links MuJoCo.
find_package(mujoco REQUIRED)
file(GLOB_RECURSE TORQ_SIMULATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/simulation/*.cpp)
add_library(torq_simulation ${TORQ_SIMULATION_SOURCES})
target_link_libraries(torq_simulation PUBLIC torq torq_io PRIVATE mujoco::mujoco PkgConfig::TINYXML2)
target_link_libraries(torq_cli PRIVATE torq_simulation)
if(TARGET torq_mujoco_tests)
  target_link_libraries(torq_mujoco_tests PRIVATE torq_simulation)
endif()
if(TARGET torq_simulation_tests)
  # The tests read MuJoCo's compiled model (mjcf geometry) and run the command line.
  target_link_libraries(torq_simulation_tests PRIVATE torq_simulation mujoco::mujoco)
  add_dependencies(torq_simulation_tests torq_cli)
endif()

# --- task files (YAML) --------------------------------------------------------------------
# src/tasks reads task files with yaml-cpp into a problem and solver options: the layer
# above the solver adapters, used by the command line, the tests and the benchmarks.
find_package(yaml-cpp REQUIRED)
file(GLOB_RECURSE TORQ_TASKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/tasks/*.cpp)
add_library(torq_tasks ${TORQ_TASKS_SOURCES})
target_link_libraries(torq_tasks PUBLIC torq_solve torq_io PRIVATE yaml-cpp)
target_link_libraries(torq_cli PRIVATE torq_tasks)
foreach(tests torq_tasks_tests torq_apps_tests torq_simulation_tests)
  if(TARGET ${tests})
    target_link_libraries(${tests} PRIVATE torq_tasks)
  endif()
endforeach()

# --- experiments (torq experiment) ------------------------------------------------------
# The experiments read the shipped task files (default: this source tree's tasks/) and write
# derived ones with yaml-cpp. Their run scheduler, trajectory comparison and figures are
# compiled into the apps tests too, which check them without the command line around them.
target_link_libraries(torq_cli PRIVATE yaml-cpp)
target_compile_definitions(torq_cli PRIVATE TORQ_TASKS_DIR="${CMAKE_SOURCE_DIR}/tasks")
if(TARGET torq_apps_tests)
  target_sources(torq_apps_tests PRIVATE ${CMAKE_SOURCE_DIR}/apps/torq/run_scheduler.cpp
                 ${CMAKE_SOURCE_DIR}/apps/torq/trajectory_rmse.cpp ${CMAKE_SOURCE_DIR}/apps/torq/figures.cpp
                 ${CMAKE_SOURCE_DIR}/apps/torq/experiment_support.cpp
                 ${CMAKE_SOURCE_DIR}/apps/torq/slurm_batch.cpp)
  target_include_directories(torq_apps_tests PRIVATE ${CMAKE_SOURCE_DIR}/apps/torq)
  target_link_libraries(torq_apps_tests PRIVATE torq_io yaml-cpp)
  add_dependencies(torq_apps_tests torq_cli)
endif()

# --- the viewer (torq view) ---------------------------------------------------------------
# The page's JavaScript lives in viewer/ with its npm packages pinned by package-lock.json.
# The build copies it to the build tree, installs the packages there (npm ci, again only when
# the lock file changes), bundles viewer/src into one script (esbuild) and embeds the page
# template and the script in torq_viewer, so `torq view` needs nothing at run time.
find_program(TORQ_NODE node REQUIRED)
find_program(TORQ_NPM npm REQUIRED)
set(TORQ_VIEWER_SOURCE_DIR ${CMAKE_SOURCE_DIR}/viewer)
set(TORQ_VIEWER_BUILD_DIR ${CMAKE_BINARY_DIR}/viewer)
set(TORQ_VIEWER_PACKAGES_STAMP ${TORQ_VIEWER_BUILD_DIR}/node_modules/.package-lock.json)
# The folder is made by the command itself, so that deleting it (to reinstall) needs no
# new configure.
add_custom_command(
  OUTPUT ${TORQ_VIEWER_PACKAGES_STAMP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TORQ_VIEWER_BUILD_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${TORQ_VIEWER_SOURCE_DIR}/package.json
          ${TORQ_VIEWER_SOURCE_DIR}/package-lock.json ${TORQ_VIEWER_BUILD_DIR}
  COMMAND ${TORQ_NPM} ci --prefix ${TORQ_VIEWER_BUILD_DIR} --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${TORQ_VIEWER_PACKAGES_STAMP}
  DEPENDS ${TORQ_VIEWER_SOURCE_DIR}/package.json ${TORQ_VIEWER_SOURCE_DIR}/package-lock.json
  COMMENT "Installing the viewer's npm packages (npm ci)")
file(GLOB TORQ_VIEWER_SCRIPTS CONFIGURE_DEPENDS ${TORQ_VIEWER_SOURCE_DIR}/src/*.js)
set(TORQ_VIEWER_BUNDLE ${TORQ_VIEWER_BUILD_DIR}/dist/torq_viewer.js)
# NODE_PATH lets esbuild find the packages of the build tree from the sources' folder.
add_custom_command(
  OUTPUT ${TORQ_VIEWER_BUNDLE}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${TORQ_VIEWER_BUILD_DIR}/node_modules
          ${TORQ_VIEWER_BUILD_DIR}/node_modules/.bin/esbuild ${TORQ_VIEWER_SOURCE_DIR}/src/main.js
          --bundle --minify --format=iife --target=es2020 --loader:.css=text --log-level=warning
          --outfile=${TORQ_VIEWER_BUNDLE}
  DEPENDS ${TORQ_VIEWER_PACKAGES_STAMP} ${TORQ_VIEWER_SCRIPTS}
  COMMENT "Bundling the viewer's script (esbuild)")
set(TORQ_EMBEDDED_VIEWER_CPP ${CMAKE_BINARY_DIR}/generated/embedded_viewer.cpp)
add_custom_command(
  OUTPUT ${TORQ_EMBEDDED_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TORQ_EMBEDDED_VIEWER_CPP}
          -DTEMPLATE=${TORQ_VIEWER_SOURCE_DIR}/page.html -DBUNDLE=${TORQ_VIEWER_BUNDLE}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${TORQ_VIEWER_BUNDLE} ${TORQ_VIEWER_SOURCE_DIR}/page.html
          ${CMAKE_SOURCE_DIR}/cmake/embed_viewer.cmake
  COMMENT "Embedding the viewer's page and script")
file(GLOB_RECURSE TORQ_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/viewer/*.cpp)
add_library(torq_viewer ${TORQ_VIEWER_SOURCES} ${TORQ_EMBEDDED_VIEWER_CPP})
# It reads solution files (torq_io) for the command line and the Python module alike.
target_link_libraries(torq_viewer PUBLIC torq torq_io)
target_link_libraries(torq_cli PRIVATE torq_viewer)
foreach(tests torq_viewer_tests torq_apps_tests)
  if(TARGET ${tests})
    target_link_libraries(${tests} PRIVATE torq_viewer)
  endif()
endforeach()

# The page in a real browser (viewer/test): a coarse instance of each reference task solved,
# viewed and opened in Debian's headless Chromium.
foreach(case iiwa_circle:30 anymal_jump:20 talos_jump:20)
  string(REPLACE ":" ";" case ${case})
  list(GET case 0 task)
  list(GET case 1 rate)
  add_test(NAME viewer.page_in_chromium.${task}
           COMMAND ${TORQ_NODE} ${TORQ_VIEWER_SOURCE_DIR}/test/view_page_test.mjs
                   $<TARGET_FILE:torq_cli> ${CMAKE_SOURCE_DIR}/tasks ${CMAKE_BINARY_DIR}/viewer_test
                   ${TORQ_VIEWER_BUILD_DIR}/node_modules ${task} ${rate})
  set_tests_properties(viewer.page_in_chromium.${task} PROPERTIES TIMEOUT 900)
  if(task STREQUAL "talos_jump")
    # It times the page's start: alone, not beside another test's solves.
    set_tests_properties(viewer.page_in_chromium.${task} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()
add_test(NAME viewer.meshes_in_chromium
         COMMAND ${TORQ_NODE} ${TORQ_VIEWER_SOURCE_DIR}/test/mesh_page_test.mjs
                 $<TARGET_FILE:torq_cli> ${CMAKE_BINARY_DIR}/viewer_test
                 ${TORQ_VIEWER_BUILD_DIR}/node_modules)
set_tests_properties(viewer.meshes_in_chromium PROPERTIES TIMEOUT 300)

# --- Python bindings (import torq) --------------------------------------------------------
# Not in sanitized or fuzzing builds: an instrumented module would need the sanitizers'
# runtime preloaded into Python, and those builds test the C++ layers.
if(NOT TORQ_SANITIZE AND NOT TORQ_FUZZ)
  add_subdirectory(python)

  # --- installation (cmake --install) ------------------------------------------------------
  # The libraries a C++ user links (find_package(torq): torq::torq for the model and
  # dynamics, torq::tasks for task files and solving), their headers, the torq command and
  # the Python module, with a CMake package that finds their dependencies again
  # (cmake/torqConfig.cmake.in).
  include(cmake/install.cmake)
endif()

# --- robustness of the readers (issue 16) -------------------------------------------------
# The mutation tests of every reader and, with TORQ_FUZZ, their libFuzzer targets; after
# everything else, since they link the readers of every layer and run the command line.
add_subdirectory(tests/fuzz)
