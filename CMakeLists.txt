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

# The runtime linked in (Release, not sanitized): libstdc++, libgcc, libgomp, Boost's
# program_options and zlib from their static archives, fmt header-only. The executables then
# load only libc, libm and METIS, which Debian ships shared only: a start takes 0.73x the time
# (ld.so's relocations of libstdc++ and the mapping of six libraries gone), and polyDual starts
# twice on most inputs (the re-execution with glibc's tunables, applications/common/startUp.cpp).
# The .deb's dependencies shrink to match (dpkg-shlibdeps).
option(POLYDUAL_STATIC_RUNTIME "Link the C++ runtime, OpenMP, Boost and zlib statically" ON)
if(POLYDUAL_STATIC_RUNTIME AND NOT POLYDUAL_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
                  OUTPUT_VARIABLE staticGomp OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_library(staticZlib NAMES libz.a)
  if(IS_ABSOLUTE "${staticGomp}" AND EXISTS "${staticGomp}" AND staticZlib)
    set(OpenMP_gomp_LIBRARY "${staticGomp}" CACHE FILEPATH "libgomp, linked in" FORCE)
    set(ZLIB_LIBRARY "${staticZlib}" CACHE FILEPATH "zlib, linked in" FORCE)
    set(ZLIB_LIBRARY_RELEASE "${staticZlib}" CACHE FILEPATH "zlib, linked in" FORCE)
    set(Boost_USE_STATIC_LIBS ON)
    set(polyDualStaticRuntime ON)
  else()
    message(STATUS "static libgomp or zlib not found: the runtime stays shared")
  endif()
endif()
if(NOT polyDualStaticRuntime)
  # A build directory configured with the option on before: find the shared libraries again.
  foreach(cached OpenMP_gomp_LIBRARY ZLIB_LIBRARY ZLIB_LIBRARY_RELEASE
                 Boost_PROGRAM_OPTIONS_LIBRARY_RELEASE)
    if("${${cached}}" MATCHES "\\.a$")
      unset(${cached} CACHE)
    endif()
  endforeach()
endif()

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
if(polyDualStaticRuntime)
  set(fmtTarget fmt::fmt-header-only)
  add_link_options(-static-libstdc++ -static-libgcc)
else()
  set(fmtTarget fmt::fmt)
endif()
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

pd_layer(core ${fmtTarget} Threads::Threads OpenMP::OpenMP_CXX)
pd_layer(geometry pd_core)
pd_layer(mesh pd_geometry pd_core)
pd_layer(io pd_mesh ZLIB::ZLIB)
pd_layer(check pd_mesh)
pd_layer(dual pd_check pd_mesh)
pd_layer(decompose pd_io pd_mesh pd_metis)

# applications/common: the applications' start-up (memory policy: replacement operator new,
# glibc huge-page re-exec), linked into the applications only, never into the library, the
# unit tests or the fuzzers (whose sanitizers check the stock allocator).
file(GLOB common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/applications/common/*.cpp)
# -version: the project version and the git commit, written at every build (only when they
# change) by cmake/version.cmake. Outside git, POLYDUAL_GIT_COMMIT names the commit.
set(POLYDUAL_GIT_COMMIT "" CACHE STRING "commit -version names when the source is not a git checkout")
set(version_source ${CMAKE_BINARY_DIR}/generated/polyDualVersion.cpp)
add_custom_target(pd_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${version_source}
          -DVERSION=${PROJECT_VERSION} -DGIT_COMMIT=${POLYDUAL_GIT_COMMIT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${version_source}
  COMMENT "polyDual version and git commit")
foreach(app polyDual checkPolyMesh)
  file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/applications/${app}/*.cpp)
  add_executable(${app} ${app_sources} ${common_sources} ${version_source})
  add_dependencies(${app} pd_version)
  target_include_directories(${app} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/applications)
endforeach()
target_link_libraries(polyDual PRIVATE pd_dual pd_decompose pd_check pd_io Boost::program_options)
target_link_libraries(checkPolyMesh PRIVATE pd_check pd_io Boost::program_options)

# Debian's python3 (numpy, VTK, NETGEN bindings): the man pages' generator, the integration tests.
find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

# Man pages written from each application's -help and -version at build time
# (cmake/help2man.py), so that they say what -help says.
option(POLYDUAL_MANPAGES "Generate the man pages from -help (needs python3)" ON)
set(man_summary_polyDual "convert a tetrahedral mesh into its polyhedral dual, an OpenFOAM polyMesh")
set(man_summary_checkPolyMesh "check an OpenFOAM polyMesh as checkMesh does, plus polyhedral checks")
set(man_pages "")
if(POLYDUAL_MANPAGES)
  if(NOT DEBIAN_PYTHON)
    message(FATAL_ERROR "POLYDUAL_MANPAGES needs python3 (or configure with -DPOLYDUAL_MANPAGES=OFF)")
  endif()
  foreach(app polyDual checkPolyMesh)
    set(page ${CMAKE_BINARY_DIR}/man/${app}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/help2man.py $<TARGET_FILE:${app}>
              "${man_summary_${app}}" ${page}
      DEPENDS ${app} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/help2man.py
      COMMENT "Man page ${app}.1 from ${app} -help" VERBATIM)
    list(APPEND man_pages ${page})
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${man_pages})
endif()

# The installed tree works on its own (README, "Installing"): bin/, etc/bashrc (puts bin on
# PATH, sets POLYDUAL_DIR), etc/openfoam-env, the tutorials to copy, the man pages.
install(TARGETS polyDual checkPolyMesh RUNTIME DESTINATION bin)
install(FILES etc/bashrc DESTINATION etc)
install(PROGRAMS etc/openfoam-env DESTINATION etc)
install(DIRECTORY tutorials/ DESTINATION share/polyDual/tutorials USE_SOURCE_PERMISSIONS
  # what the tutorials' Allrun scripts write, should they have been run in the source tree
  REGEX "/(tet|poly|hex|run|results|__pycache__)$" EXCLUDE
  REGEX "/log\\.[^/]*$" EXCLUDE REGEX "\\.msh$" EXCLUDE PATTERN .gitignore EXCLUDE)
if(man_pages)
  install(FILES ${man_pages} DESTINATION share/man/man1)
endif()

# make install and cpack install what was built and build nothing themselves (as cmake --install):
# a cpack while tests run this build tree's binaries (test_install.py) must not relink them.
# Build first (./Allwmake, cmake --build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

# A Debian package (cpack -G DEB): the same tree under /opt/polyDual, as OpenFOAM's own
# packages install under /opt (source /opt/polyDual/etc/bashrc). Library dependencies from
# dpkg-shlibdeps; the tools the tutorials run are suggestions.
set(CPACK_PACKAGE_NAME polyDual)
set(CPACK_PACKAGE_VENDOR "polyDual")
set(CPACK_PACKAGE_CONTACT "polyDual developers <polydual@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "polyhedral duals of tetrahedral meshes, written as OpenFOAM polyMesh cases")
set(CPACK_PACKAGE_DESCRIPTION
    "polyDual converts Gmsh, NETGEN and OpenFOAM tet meshes into their polyhedral duals; checkPolyMesh checks polyMesh cases as checkMesh does. Source /opt/polyDual/etc/bashrc to put them on PATH.")
set(CPACK_PACKAGING_INSTALL_PREFIX /opt/polyDual)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "openfoam, gmsh, python3-netgen, gnuplot-nox | gnuplot, python3-numpy, python3-vtk9")
include(CPack)

if(POLYDUAL_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  file(GLOB_RECURSE unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/*.cpp)
  add_executable(unitTests ${unit_sources})
  target_link_libraries(unitTests PRIVATE pd_dual pd_decompose pd_check pd_io GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(unitTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  # The applications' start-up (its replacement operator new) with its own tests, apart from
  # unitTests, which keep the stock allocator.
  file(GLOB_RECURSE application_test_sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/test/applications/*.cpp)
  add_executable(applicationTests ${application_test_sources}
                 ${CMAKE_CURRENT_SOURCE_DIR}/applications/common/startUp.cpp)
  target_include_directories(applicationTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/applications)
  target_link_libraries(applicationTests PRIVATE pd_core GTest::gtest_main)
  gtest_discover_tests(applicationTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# Integration tests: Python scripts running the real tools (Gmsh, NETGEN, OpenFOAM) against
# the applications of this build tree (test_install.py: against its install and its package).
file(GLOB integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/integration/test_*.py)
foreach(script ${integration_tests})
  get_filename_component(name ${script} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME integration.${name} COMMAND ${DEBIAN_PYTHON} ${script})
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "POLYDUAL_BIN=${CMAKE_BINARY_DIR};POLYDUAL_TEST_WORK=${CMAKE_BINARY_DIR}/test-work;PYTHONDONTWRITEBYTECODE=1;POLYDUAL_CMAKE=${CMAKE_COMMAND};POLYDUAL_CPACK=${CMAKE_CPACK_COMMAND}"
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
