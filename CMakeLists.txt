cmake_minimum_required(VERSION 3.25)
project(clogmap VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the engine is useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(CLOGMAP_NATIVE "Tune for the build machine (-march=native); binaries may not run elsewhere" OFF)
option(CLOGMAP_TESTS "Build the doctest suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# sqrt may be vectorised only without errno; nothing here reads errno.
add_compile_options(-fno-math-errno)
# No fused multiply-add contraction: the vector clones of the hot loops (target_clones) then
# give the same bits as the scalar one, so results do not depend on the CPU a build runs on.
add_compile_options(-ffp-contract=off)
if(CLOGMAP_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# engine: one simulation, single-threaded, no I/O, no JSON.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/*.cpp)
add_library(clogmap_engine STATIC ${ENGINE_SOURCES})
target_include_directories(clogmap_engine PUBLIC ${CMAKE_SOURCE_DIR})
# `omp simd` hints only: no OpenMP runtime, no threads in the engine.
target_compile_options(clogmap_engine PRIVATE -fopenmp-simd)

# config: run config and result as JSON.
file(GLOB CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/*.cpp)
add_library(clogmap_config STATIC ${CONFIG_SOURCES})
target_link_libraries(clogmap_config PUBLIC clogmap_engine nlohmann_json::nlohmann_json)
target_compile_definitions(clogmap_config PUBLIC CLOGMAP_VERSION="${PROJECT_VERSION}")

# sweep: tasks, scheduling, journal, aggregation, outputs (HDF5 lives in one file).
file(GLOB SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sweep/*.cpp)
add_library(clogmap_sweep STATIC ${SWEEP_SOURCES})
target_link_libraries(clogmap_sweep PUBLIC clogmap_config hdf5::hdf5 OpenMP::OpenMP_CXX Eigen3::Eigen)
# generated/source_revision.hpp: the commit the build came from, for results.h5 and --version.
add_custom_target(clogmap_source_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/source_revision.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/source_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/source_revision.hpp
  COMMENT "source revision")
add_dependencies(clogmap_sweep clogmap_source_revision)
target_include_directories(clogmap_sweep PUBLIC ${CMAKE_BINARY_DIR}/generated)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
add_executable(clogmap ${CLI_SOURCES})
target_link_libraries(clogmap PRIVATE clogmap_sweep CLI11::CLI11)
# Where `clogmap plot` and `clogmap render` find plot/*.py when not installed beside the binary.
target_compile_definitions(clogmap PRIVATE CLOGMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE clogmap_sweep)
endforeach()

if(CLOGMAP_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  include(doctest)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(clogmap_tests ${TEST_SOURCES})
  target_link_libraries(clogmap_tests PRIVATE clogmap_sweep doctest::doctest)
  target_compile_definitions(clogmap_tests PRIVATE
    CLOGMAP_BINARY="$<TARGET_FILE:clogmap>"
    CLOGMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(clogmap_tests clogmap)
  doctest_discover_tests(clogmap_tests)
  # The physics laws, the contact law and short whole runs once more on each instruction-set
  # path forced by CLOGMAP_ISA (the golden test compares the paths' final states bit for bit);
  # a path this CPU lacks shows as skipped.
  foreach(isa scalar avx2 avx512)
    add_test(NAME isa_${isa}_physics
             COMMAND clogmap_tests "--source-file=*test_physics.cpp,*test_contact.cpp,*test_run.cpp")
    set_tests_properties(isa_${isa}_physics PROPERTIES ENVIRONMENT CLOGMAP_ISA=${isa}
                         SKIP_REGULAR_EXPRESSION "CLOGMAP_ISA: this CPU cannot run")
  endforeach()
  # Every "docs/model.md §N" in code, tests and docs names a section that exists, so that a
  # renumbered specification cannot leave citations pointing at the wrong text.
  add_test(NAME model_citations
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/check_model_citations.py ${CMAKE_SOURCE_DIR})
  # The Python side's one reader of a results folder (plot/clogmap_results.py) on folders the
  # engine made (tests/data/results_tiny*), and validate/check.py's verdicts on synthetic sweeps.
  # -B and no cache provider: nothing written into the source tree.
  add_test(NAME python_results
           COMMAND /usr/bin/python3 -B -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/test_results.py)
  # The Bo_c(kappa) figure's numbers against the committed headline search, converted by hand.
  add_test(NAME python_bond_kappa
           COMMAND /usr/bin/python3 -B -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/test_bond_kappa.py)
  # The clog rate for any load (P(clog | N), phi_c(N)) on synthetic slices with known answers and
  # on the committed recirculating folder tests/data/results_tiny_recirculate, and its figure.
  add_test(NAME python_clog_rate_load
           COMMAND /usr/bin/python3 -B -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/test_clog_rate_load.py)
endif()
