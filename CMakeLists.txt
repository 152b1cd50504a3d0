# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(elbow VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(doctest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

# Warnings on everywhere. No fast-math and no fused multiply-add contraction, so a value
# is rounded the same way whether it lands in a vector lane or in a scalar remainder loop:
# 1 and N threads stay bitwise identical. (-fno-math-errno only lets sqrt vectorise; the
# results are the same IEEE values.)
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno)
# Elbow is built where it runs: tune for this CPU (vector units for the contact kernels).
option(ELBOW_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
if(ELBOW_NATIVE)
  add_compile_options(-march=native)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer build of everything (scripts/run_tests.sh
# builds it in build-asan and runs the fast tests and the broken-input corpus in it).
option(ELBOW_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ELBOW_SANITIZE)
  # -fno-sanitize=vptr: oneTBB 2021.8's flow graph (graph_task::destruct_and_deallocate, in
  # its headers) downcasts a task after its destructor ran, which the vptr check flags in
  # every graph run; the other undefined-behaviour checks stay on and stop the test.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer (docs/design.md, "Layers"), each linking only the one below:
#   components <- systems <- engine/core <- engine/io <- engine/scene <- engine/run <- engine/app
# A call from a lower layer into a higher one does not link (static libraries resolve in
# link order), and cmake/check_layers.cmake, a build step, fails the build on an include
# of a higher layer.
file(GLOB_RECURSE ELBOW_ALL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/components/*.[hc]pp ${CMAKE_SOURCE_DIR}/systems/*.[hc]pp
  ${CMAKE_SOURCE_DIR}/engine/*.[hc]pp)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/layer_check.stamp
                   COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                           -DSTAMP=${CMAKE_BINARY_DIR}/layer_check.stamp
                           -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
                   DEPENDS ${ELBOW_ALL_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
                   COMMENT "Checking the layer rule (no include of a higher layer)")
add_custom_target(elbow_layer_check DEPENDS ${CMAKE_BINARY_DIR}/layer_check.stamp)

set(ELBOW_LAYERS components systems engine/core engine/io engine/scene engine/run engine/app)
set(ELBOW_BELOW "")
foreach(layer ${ELBOW_LAYERS})
  string(REPLACE "/" "_" name ${layer})
  string(REPLACE "engine_" "" name ${name})
  set(target elbow_${name})
  file(GLOB_RECURSE layer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${layer}/*.cpp)
  list(FILTER layer_sources EXCLUDE REGEX ".*/engine/app/main\\.cpp$")
  add_library(${target} STATIC ${layer_sources})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR})
  add_dependencies(${target} elbow_layer_check)
  if(ELBOW_BELOW)
    target_link_libraries(${target} PUBLIC ${ELBOW_BELOW})
  else()
    target_link_libraries(${target} PUBLIC Eigen3::Eigen TBB::tbb HDF5::HDF5
      tomlplusplus::tomlplusplus CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
  endif()
  set(ELBOW_BELOW ${target})
endforeach()
# The top layer: what the executable, the tests and the benchmarks link.
add_library(elbow_engine ALIAS elbow_app)

# `elbow --version`: the git revision, taken at every build (cmake/git_revision.cmake writes
# the header only when the revision changes; "unknown" outside git).
set(ELBOW_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/elbow_revision.hpp)
add_custom_target(elbow_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUTPUT=${ELBOW_REVISION_HEADER} -DVERSION=${PROJECT_VERSION}
                          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
                  BYPRODUCTS ${ELBOW_REVISION_HEADER}
                  COMMENT "git revision for elbow --version")

add_executable(elbow engine/app/main.cpp)
target_link_libraries(elbow PRIVATE elbow_engine)
target_include_directories(elbow PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(elbow elbow_revision)

# The files the binary runs with (engine/io/data_files.hpp): staged beside it in the build
# folder as share/elbow, installed as PREFIX/share/elbow. The binary never reads the source
# folder, so a build or an install can be moved.
file(GLOB ELBOW_DATA_SCENES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenes/*.toml)
set(ELBOW_DATA_SCRIPTS ${CMAKE_SOURCE_DIR}/scripts/plot_probes.py
                       ${CMAKE_SOURCE_DIR}/scripts/plot_study.py
                       ${CMAKE_SOURCE_DIR}/scripts/plot_wear.py
                       ${CMAKE_SOURCE_DIR}/scripts/plot_sweep.py
                       ${CMAKE_SOURCE_DIR}/scripts/plot_pressure.py)
set(ELBOW_STAGED "")
foreach(file ${ELBOW_DATA_SCENES} ${ELBOW_DATA_SCRIPTS})
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${file})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/share/elbow/${rel}
                     COMMAND ${CMAKE_COMMAND} -E copy ${file} ${CMAKE_BINARY_DIR}/share/elbow/${rel}
                     DEPENDS ${file})
  list(APPEND ELBOW_STAGED ${CMAKE_BINARY_DIR}/share/elbow/${rel})
endforeach()
add_custom_target(elbow_data ALL DEPENDS ${ELBOW_STAGED})
add_dependencies(elbow elbow_data)
install(TARGETS elbow RUNTIME DESTINATION bin)
install(FILES ${ELBOW_DATA_SCENES} DESTINATION share/elbow/scenes)
install(FILES ${ELBOW_DATA_SCRIPTS} DESTINATION share/elbow/scripts)

file(GLOB ELBOW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(src ${ELBOW_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE elbow_engine)
  target_compile_definitions(${name} PRIVATE ELBOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

enable_testing()
file(GLOB ELBOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(elbow_tests ${ELBOW_TEST_SOURCES})
target_link_libraries(elbow_tests PRIVATE elbow_engine doctest::doctest)
target_compile_definitions(elbow_tests PRIVATE ELBOW_BINARY="$<TARGET_FILE:elbow>"
                           ELBOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(elbow_tests PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(elbow_tests elbow elbow_revision)
# One ctest entry per test file (doctest filters by source file), so ctest -j runs
# files concurrently and test-case names may contain any character.
foreach(src ${ELBOW_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_")
    add_test(NAME ${name} COMMAND elbow_tests --source-file=*${name}.cpp --duration=true
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endif()
endforeach()
# The benchmark harness end to end (bench/harness.py --quick: a small matrix, no timings
# asserted; ~20 s on 2 cores).
add_test(NAME bench_harness_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/bench/harness.py --quick
                 --elbow $<TARGET_FILE:elbow> --out ${CMAKE_BINARY_DIR}/harness_quick)
# The growth study end to end (bench/growth.py --quick: 1e3 and 1e4 particles and the
# default gas grid, a few steps each, no timings asserted; ~15 s on 2 cores).
add_test(NAME bench_growth_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/bench/growth.py --quick
                 --bench-dem $<TARGET_FILE:bench_dem> --bench-gas $<TARGET_FILE:bench_gas>
                 --out ${CMAKE_BINARY_DIR}/growth_quick)
# The layer check can fail: on a small tree whose io layer includes the run layer it must name
# the file, the line and both layers (cmake/check_layers.cmake).
add_test(NAME layer_check_refuses_back_include
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}/tests/layer_violation
                 -DSTAMP=${CMAKE_BINARY_DIR}/layer_violation.stamp
                 -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layer_check_refuses_back_include PROPERTIES PASS_REGULAR_EXPRESSION
  "engine/io/back_include.cpp:2: includes engine/run/simulation.hpp: engine/io[ \n]+may not[ \n]+include engine/run")
