# SPDX-License-Identifier: GPL-2.0-only
# IsoPack: a LAMMPS plugin (isopackplugin.so), its unit tests and its LAMMPS integration tests.
#
#   cmake -S . -B build -DLAMMPS_SOURCE_DIR=<lammps>/ -DLAMMPS_BINARY_DIR=<folder of lmp, liblammps.so>
#
# The plugin is not linked to liblammps: its symbols resolve against the host at dlopen. It must be
# compiled against the source tree of exactly the host's version (doc/lammps-facts.md), which the
# plugin checks again when it is loaded.
cmake_minimum_required(VERSION 3.16)
project(isopack VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (the folder holding src/ and cmake/)")
set(LAMMPS_BINARY_DIR "" CACHE PATH "Folder holding the host's lmp and liblammps.so")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of the host: smallbig, bigbig, smallsmall")
# the test suites need GoogleTest (Debian's libgtest-dev): on by default when it is found, off otherwise, so
# that the plain recipe of doc/install.md builds the plugin on a machine without it
find_package(GTest QUIET)
option(ISOPACK_TESTS "Build the GoogleTest suites (default: on when GoogleTest is found)" ${GTest_FOUND})
if(NOT ISOPACK_TESTS AND NOT GTest_FOUND)
  message(STATUS "IsoPack: GoogleTest not found, the test suites are not built (-DISOPACK_TESTS=ON needs it)")
endif()

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' is not a LAMMPS source tree (no src/version.h)")
endif()
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" lammps_version_line REGEX "LAMMPS_VERSION")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" LAMMPS_BUILT_VERSION "${lammps_version_line}")
message(STATUS "IsoPack: building against LAMMPS '${LAMMPS_BUILT_VERSION}' from ${LAMMPS_SOURCE_DIR}")
# as LAMMPS's examples/plugins/LAMMPSInterfaceCXX.cmake: one of the host's integer-size settings
set(LAMMPS_SIZES_VALUES smallbig bigbig smallsmall)
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS ${LAMMPS_SIZES_VALUES})
string(TOLOWER "${LAMMPS_SIZES}" lammps_sizes_lower)
if(NOT lammps_sizes_lower IN_LIST LAMMPS_SIZES_VALUES)
  message(FATAL_ERROR "LAMMPS_SIZES='${LAMMPS_SIZES}': expected one of smallbig (LAMMPS's default), bigbig, "
    "smallsmall, the -DLAMMPS_SIZES the host LAMMPS was built with")
endif()
string(TOUPPER "${LAMMPS_SIZES}" lammps_sizes_upper)

find_package(MPI REQUIRED COMPONENTS CXX)

# ---------------------------------------------------------------- the plugin
# Styles are compiled once into an object library; the registration file (isopack_plugin.cpp) is
# compiled per plugin module, so the test-only mismatched module costs one file.
# Listed, not globbed (as LAMMPS's plugin examples): a new style adds its files here.
set(ISOPACK_PAIR_SOURCES
  src/pair_gran_hertz_mindlin.cpp src/pair_gran_hertz_mindlin_batched.cpp
  src/pair_gran_hertz_mindlin_coefficients.cpp src/pair_gran_hertz_mindlin_near.cpp
  src/pair_gran_hertz_mindlin_scalar.cpp)
set(ISOPACK_STYLE_SOURCES ${ISOPACK_PAIR_SOURCES}
  src/fix_checkpoint.cpp src/fix_neigh_history_gran_hertz_mindlin.cpp
  src/check_variables.cpp src/state_files.cpp src/compute_contact_local.cpp src/compute_contact_fabric.cpp src/compute_packing.cpp
  src/compute_structure_factor.cpp src/force_carrying_contacts.cpp
  src/fix_press_quasistatic.cpp src/fix_press_quasistatic_measure.cpp src/fix_press_quasistatic_settings.cpp
  src/fix_press_quasistatic_outputs.cpp src/fix_press_quasistatic_integrate.cpp
  src/fix_relax_quasistatic.cpp src/fix_relax_quasistatic_settings.cpp)
add_library(isopack_styles OBJECT ${ISOPACK_STYLE_SOURCES})
set_target_properties(isopack_styles PROPERTIES POSITION_INDEPENDENT_CODE ON)

function(isopack_lammps_target target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${LAMMPS_SOURCE_DIR}/src)
  target_compile_definitions(${target} PRIVATE LAMMPS_${lammps_sizes_upper}
    OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(${target} PRIVATE MPI::MPI_CXX)
  # sqrt without the errno branch: the contact loop is bound by square roots and divisions
  # -fopenmp-simd everywhere: pair_gran_hertz_mindlin.h brings the batch kernel's pragma to every
  # file that includes it (no other file has one).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-math-errno -fopenmp-simd)
endfunction()
isopack_lammps_target(isopack_styles)
# The batched contact loop of gran/hertz/mindlin: `#pragma omp simd` (no OpenMP runtime), and
# no FP traps so that its selects can evaluate both sides (results are unchanged).
# No FMA contraction either: the batched law then gives the bits of the scalar law of contact_law.h
# (AVX-512 with FMA measured no faster). All the pair style's files, so that both loops are alike.
set(ISOPACK_BATCH_OPTIONS "-fopenmp-simd;-fno-trapping-math;-ffp-contract=off")
set_source_files_properties(${ISOPACK_PAIR_SOURCES} PROPERTIES COMPILE_OPTIONS "${ISOPACK_BATCH_OPTIONS}")
# fix press/quasistatic remaps the atoms with LAMMPS's arithmetic (Domain::x2lamda, lamda2x) and, with
# integrate yes, moves them with fix nve/sphere's, both built without FMA: no contraction there either (a
# -march with FMA would otherwise change the last bits); its sums are made in two files, alike
set_source_files_properties(src/fix_press_quasistatic.cpp src/fix_press_quasistatic_integrate.cpp
  src/fix_press_quasistatic_measure.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

function(isopack_plugin_module target outdir)
  add_library(${target} MODULE ${PROJECT_SOURCE_DIR}/src/isopack_plugin.cpp $<TARGET_OBJECTS:isopack_styles>)
  set_target_properties(${target} PROPERTIES PREFIX "" SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${outdir})
  isopack_lammps_target(${target})
  target_link_options(${target} PRIVATE -rdynamic)
endfunction()
isopack_plugin_module(isopackplugin ${CMAKE_BINARY_DIR}/plugin)
# `cmake --install build [--prefix DIR]`: the plugin into DIR/lib/isopack (default prefix
# ~/.local, as LAMMPS's plugin examples), for LAMMPS_PLUGIN_PATH or `plugin load`
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX "$ENV{HOME}/.local" CACHE PATH "Install prefix" FORCE)
endif()
install(TARGETS isopackplugin LIBRARY DESTINATION lib/isopack)

# FFTW3 (double precision), the FFT library LAMMPS is built with: compute structure/factor.
find_path(FFTW3_INCLUDE_DIR fftw3.h)
find_library(FFTW3_LIBRARY NAMES fftw3)
if(NOT FFTW3_INCLUDE_DIR OR NOT FFTW3_LIBRARY)
  message(FATAL_ERROR "FFTW3 not found (fftw3.h, libfftw3): install libfftw3-dev or set FFTW3_INCLUDE_DIR and FFTW3_LIBRARY")
endif()
function(isopack_link_fftw target)
  target_include_directories(${target} PRIVATE ${FFTW3_INCLUDE_DIR})
  target_link_libraries(${target} PRIVATE ${FFTW3_LIBRARY})
endfunction()
isopack_link_fftw(isopack_styles)
isopack_link_fftw(isopackplugin)

if(NOT ISOPACK_TESTS)
  return()
endif()

enable_testing()
if(NOT GTest_FOUND)
  message(FATAL_ERROR "ISOPACK_TESTS=ON needs GoogleTest (Debian: apt-get install libgtest-dev), or -DISOPACK_TESTS=OFF")
endif()

# ------------------------------------------------ unit tests: no LAMMPS at all
add_executable(isopack_unit_tests
  tests/unit/test_cell_controller.cpp tests/unit/test_contact_batch.cpp tests/unit/test_contact_law.cpp
  tests/unit/test_deck_variables.cpp tests/unit/test_equilibrium_test.cpp tests/unit/test_fabric_tensor.cpp
  tests/unit/test_host_check.cpp tests/unit/test_whole_files.cpp
  tests/unit/test_packing_metrics.cpp tests/unit/test_relaxation.cpp tests/unit/test_structure_factor.cpp)
target_include_directories(isopack_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(isopack_unit_tests PRIVATE GTest::gtest_main)
isopack_link_fftw(isopack_unit_tests)    # structure_factor.h
# the batched law compiled as in the plugin, vectorised
set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/unit/test_contact_batch.cpp PROPERTIES
  COMPILE_OPTIONS "${ISOPACK_BATCH_OPTIONS}")
add_test(NAME unit COMMAND isopack_unit_tests)

# ------------------------------- integration tests: a LAMMPS instance in-process
find_library(LAMMPS_LIBRARY NAMES lammps PATHS ${LAMMPS_BINARY_DIR} NO_DEFAULT_PATH REQUIRED)
add_executable(isopack_lammps_tests
  tests/lammps/main.cpp tests/lammps/lammps_session.cpp tests/lammps/packing_data.cpp
  tests/lammps/contact_rows.cpp tests/lammps/outputs_file.cpp
  tests/lammps/test_check_variables.cpp tests/lammps/test_state_files.cpp tests/lammps/test_compute_contact_local.cpp
  tests/lammps/test_compute_contact_fabric.cpp tests/lammps/test_compute_packing.cpp tests/lammps/test_compute_structure_factor.cpp
  tests/lammps/test_fix_press_quasistatic.cpp tests/lammps/test_fix_press_quasistatic_integrate.cpp
  tests/lammps/test_fix_relax_quasistatic.cpp tests/lammps/test_fix_checkpoint.cpp
  tests/lammps/test_pair_gran_hertz_mindlin.cpp tests/lammps/test_plugin.cpp
  tests/lammps/reference_file.cpp tests/lammps/test_reference_data.cpp)
target_include_directories(isopack_lammps_tests PRIVATE ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR}/tests/lammps ${LAMMPS_SOURCE_DIR}/src)
target_compile_definitions(isopack_lammps_tests PRIVATE LAMMPS_${lammps_sizes_upper}
  OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX
  ISOPACK_PLUGIN_FILE="$<TARGET_FILE:isopackplugin>"
  ISOPACK_PLUGIN_DIR="$<TARGET_FILE_DIR:isopackplugin>"
  ISOPACK_MISMATCH_PLUGIN_FILE="$<TARGET_FILE:isopack_mismatch_test>"
  ISOPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ISOPACK_TEST_TMPDIR="${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
target_link_libraries(isopack_lammps_tests PRIVATE ${LAMMPS_LIBRARY} MPI::MPI_CXX GTest::gtest)
set_target_properties(isopack_lammps_tests PROPERTIES BUILD_RPATH ${LAMMPS_BINARY_DIR})
add_dependencies(isopack_lammps_tests isopackplugin)
isopack_link_fftw(isopack_lammps_tests)    # structure_factor.h as the reference

# The same plugin, built as if for another LAMMPS version: the host must refuse it.
isopack_plugin_module(isopack_mismatch_test ${CMAKE_BINARY_DIR}/mismatch)
target_compile_definitions(isopack_mismatch_test PRIVATE ISOPACK_PRETEND_BUILT_VERSION="1 Jan 2001")
isopack_link_fftw(isopack_mismatch_test)

# the mpirun words of the 2-rank run from their one definition (tools/mpi-prefix, as ./isopack lmp -np
# and the drivers use them), decided when configuring
execute_process(COMMAND ${PROJECT_SOURCE_DIR}/tools/mpi-prefix 2 OUTPUT_VARIABLE ISOPACK_MPIRUN
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE mpi_prefix_status)
if(NOT mpi_prefix_status EQUAL 0 OR ISOPACK_MPIRUN STREQUAL "")
  message(FATAL_ERROR "tools/mpi-prefix 2 failed (${mpi_prefix_status}): cannot form the 2-rank test command")
endif()
string(REPLACE "\n" ";" ISOPACK_MPIRUN "${ISOPACK_MPIRUN}")
add_test(NAME lammps_np1 COMMAND isopack_lammps_tests)
add_test(NAME lammps_np2 COMMAND ${ISOPACK_MPIRUN} $<TARGET_FILE:isopack_lammps_tests>)
set_tests_properties(lammps_np1 lammps_np2 PROPERTIES ENVIRONMENT "LAMMPS_PLUGIN_PATH=")
