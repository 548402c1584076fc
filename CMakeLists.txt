cmake_minimum_required(VERSION 3.18)
project(cuspidal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Debian 12 packages: GMP (gmpxx), MPFR, FLINT 2.9, Arb 2.23 (libflint-arb), Boost, CGAL, Catch2.
find_path(GMP_INCLUDE_DIR gmpxx.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_path(FLINT_INCLUDE_DIR flint/flint.h REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
find_path(ARB_INCLUDE_DIR arb.h PATHS /usr/include /usr/include/flint REQUIRED)
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(CAIRO IMPORTED_TARGET cairo)
endif()

add_library(cuspidal_deps INTERFACE)
target_include_directories(cuspidal_deps INTERFACE ${GMP_INCLUDE_DIR} ${FLINT_INCLUDE_DIR}/flint ${ARB_INCLUDE_DIR}
                           ${CMAKE_SOURCE_DIR})
target_link_libraries(cuspidal_deps INTERFACE ${ARB_LIBRARY} ${FLINT_LIBRARY} ${MPFR_LIBRARY}
                      ${GMPXX_LIBRARY} ${GMP_LIBRARY} Threads::Threads)

# Before any find_package(CGAL): CGAL's configuration turns BUILD_TESTING off otherwise.
include(CTest)

add_subdirectory(algebra)
add_subdirectory(kinematics)
add_subdirectory(elimination)
add_subdirectory(roots)
add_subdirectory(apps)
add_subdirectory(bench)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
