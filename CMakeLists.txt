cmake_minimum_required(VERSION 3.20)
project(polyDual VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POLYDUAL_WERROR "Treat warnings as errors" ON)
option(POLYDUAL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(POLYDUAL_TESTS "Build the unit tests" ON)
# Assertion tiers (geogram-style): 0 = always-on checks only, 1 = debug, 2 = paranoid.
set(POLYDUAL_ASSERT_LEVEL "" CACHE STRING "0 always, 1 debug, 2 paranoid (default: 1 for Debug, 0 otherwise)")

add_compile_options(-Wall -Wextra -Wshadow)
if(POLYDUAL_WERROR)
  add_compile_options(-Werror)
endif()
option(POLYDUAL_FUZZ "Build the readers' fuzz targets with libFuzzer (clang; implies the sanitizers)" OFF)
if(POLYDUAL_FUZZ)
  set(POLYDUAL_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()
if(POLYDUAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Link-time optimisation for Release: the per-cell and per-face geometry (tet centres, face
# centres, skewness) lives in other translation units than the loops that call it; measured
# 4-5 % less CPU time at 2.2M tets.
option(POLYDUAL_LTO "Link-time optimisation in Release builds" ON)
if(POLYDUAL_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT POLYDUAL_SANITIZE)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT ipoSupported OUTPUT ipoOutput)
  if(ipoSupported)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endif()
if(POLYDUAL_ASSERT_LEVEL STREQUAL "")
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set(POLYDUAL_ASSERT_LEVEL 1)
  else()
    set(POLYDUAL_ASSERT_LEVEL 0)
  endif()
endif()
add_compile_definitions(PD_ASSERT_LEVEL=${POLYDUAL_ASSERT_LEVEL})

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
# METIS: the graph partitioner of polyDual -decompose (Debian: libmetis-dev).
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(NOT METIS_INCLUDE_DIR OR NOT METIS_LIBRARY)
  message(FATAL_ERROR "METIS not found (metis.h, libmetis): polyDual -decompose needs it; "
                      "install Debian's libmetis-dev (etc/install-deps does)")
endif()
add_library(pd_metis INTERFACE)
target_include_directories(pd_metis INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(pd_metis INTERFACE ${METIS_LIBRARY})

# One library target per layer of src/, each depending only on the layers below it.
function(pd_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(pd_${name} STATIC ${sources})
  target_include_directories(pd_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(pd_${name} PUBLIC ${ARGN})
endfunction()

pd_layer(core fmt::fmt Threads::Threads OpenMP::OpenMP_CXX ZLIB::ZLIB)
pd_layer(geometry pd_core)
pd_layer(mesh pd_geometry pd_core)
pd_layer(io pd_mesh)
pd_layer(check pd_mesh)
pd_layer(dual pd_check pd_mesh)
pd_layer(decompose pd_io pd_mesh pd_metis)

# applications/common: the applications' start-up (memory policy: replacement operator new,
# glibc huge-page re-exec), linked into the applications only, never into the library, the
# unit tests or the fuzzers (whose sanitizers check the stock allocator).
file(GLOB common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/applications/common/*.cpp)
foreach(app polyDual checkPolyMesh)
  file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/applications/${app}/*.cpp)
  add_executable(${app} ${app_sources} ${common_sources})
  target_include_directories(${app} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/applications)
endforeach()
target_link_libraries(polyDual PRIVATE pd_dual pd_decompose pd_check pd_io Boost::program_options)
target_link_libraries(checkPolyMesh PRIVATE pd_check pd_io Boost::program_options)

install(TARGETS polyDual checkPolyMesh RUNTIME DESTINATION bin)

if(POLYDUAL_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  file(GLOB_RECURSE unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/*.cpp)
  add_executable(unitTests ${unit_sources})
  target_link_libraries(unitTests PRIVATE pd_dual pd_decompose pd_check pd_io GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(unitTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# Integration tests: Python scripts running the real tools (Gmsh, NETGEN, OpenFOAM) against
# the applications of this build tree. Debian's python3 has numpy, VTK and NETGEN bindings.
find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/integration/test_*.py)
foreach(script ${integration_tests})
  get_filename_component(name ${script} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME integration.${name} COMMAND ${DEBIAN_PYTHON} ${script})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "POLYDUAL_BIN=${CMAKE_BINARY_DIR};POLYDUAL_TEST_WORK=${CMAKE_BINARY_DIR}/test-work;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 1500 LABELS integration)
  # A script opts into the sanitizer run (Alltest) with a line "# ctest-labels: sanitize".
  file(STRINGS ${script} extra_labels REGEX "^# ctest-labels:")
  if(extra_labels)
    string(REGEX REPLACE "^# ctest-labels: *" "" extra_labels "${extra_labels}")
    set_property(TEST integration.${name} APPEND PROPERTY LABELS ${extra_labels})
  endif()
endforeach()

# Fuzz targets (test/fuzz): with POLYDUAL_FUZZ, libFuzzer executables (test/fuzz/run); in every
# build, the same code with a replay main, run by ctest on the committed seed corpora and crash
# inputs (also under the sanitizers).
foreach(target msh netgenVol netgenNeutral polyMesh)
  if(POLYDUAL_FUZZ)
    add_executable(fuzz_${target} test/fuzz/fuzzReaders.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} test/fuzz/fuzzReaders.cpp test/fuzz/replayMain.cpp)
  endif()
  target_compile_definitions(fuzz_${target} PRIVATE PD_FUZZ_TARGET_${target})
  target_link_libraries(fuzz_${target} PRIVATE pd_dual pd_io)
  if(NOT POLYDUAL_FUZZ)
    add_test(NAME fuzz.${target} COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/corpus/${target}
             ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/crashes/${target})
    set_tests_properties(fuzz.${target} PROPERTIES LABELS "fuzz;sanitize" TIMEOUT 600)
  endif()
endforeach()
