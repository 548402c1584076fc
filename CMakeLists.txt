cmake_minimum_required(VERSION 3.18)
project(cuspidal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The libraries also go into a shared object (the Python module, apps/frontends/python).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Position-independent code may still inline and call directly within the project: nothing
# interposes its functions.
add_compile_options(-fno-semantic-interposition)

# -DCUSPIDAL_SANITIZE=ON: the whole project under AddressSanitizer and UndefinedBehaviorSanitizer
# (README, "Hostile input, sanitizers, fuzzing"); every program of the build then carries the
# leak suppressions of tests/sanitizer/lsan.supp (third-party libraries only, each explained
# there). Any undefined behaviour stops the program.
option(CUSPIDAL_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(CUSPIDAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# -DCUSPIDAL_FUZZ=ON (with CXX=clang++): the parsers' libFuzzer targets (tests/fuzz), the whole
# project instrumented for coverage and under AddressSanitizer and UBSan.
option(CUSPIDAL_FUZZ "build the libFuzzer targets (clang)" OFF)
if(CUSPIDAL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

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

if(CUSPIDAL_SANITIZE)
  # Every program of the build carries the sanitizers' defaults (leak detection on, the
  # suppressions of tests/sanitizer/lsan.supp), however it is started: ctest, a script, by hand.
  file(READ ${CMAKE_SOURCE_DIR}/tests/sanitizer/lsan.supp lsan_supp)
  string(REPLACE "\\" "\\\\" lsan_supp "${lsan_supp}")
  string(REPLACE "\"" "\\\"" lsan_supp "${lsan_supp}")
  string(REPLACE "\n" "\\n" lsan_supp "${lsan_supp}")
  file(WRITE ${CMAKE_BINARY_DIR}/generated/sanitizer_defaults.cpp
       "// Generated from tests/sanitizer/lsan.supp by CMakeLists.txt (CUSPIDAL_SANITIZE).\n"
       "extern \"C\" const char* __asan_default_options() { return \"detect_leaks=1\"; }\n"
       "extern \"C\" const char* __ubsan_default_options() { return \"print_stacktrace=1:halt_on_error=1\"; }\n"
       "extern \"C\" const char* __lsan_default_suppressions() { return \"${lsan_supp}\"; }\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/sanitizer/lsan.supp)
  function(cuspidal_executables dir out)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    set(found)
    foreach(t ${targets})
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "EXECUTABLE")
        list(APPEND found ${t})
      endif()
    endforeach()
    foreach(d ${subdirs})
      cuspidal_executables(${d} sub)
      list(APPEND found ${sub})
    endforeach()
    set(${out} ${found} PARENT_SCOPE)
  endfunction()
  cuspidal_executables(${CMAKE_SOURCE_DIR} all_executables)
  foreach(t ${all_executables})
    target_sources(${t} PRIVATE ${CMAKE_BINARY_DIR}/generated/sanitizer_defaults.cpp)
  endforeach()
endif()

# ---------------------------------------------------------------- install
# `cmake --install build --prefix P`: bin/cuspidal; lib/libcuspidal.so, the engine (the modules
# algebra, kinematics, roots, elimination, apps/edges/files, apps/edges/io, apps/analyses/engine in one shared library); their
# headers under include/cuspidal/ (as in the tree: #include "apps/analyses/engine/cusp_engine.hpp");
# a CMake package (find_package(cuspidal) -> cuspidal::cuspidal) and lib/pkgconfig/cuspidal.pc;
# the Python module under lib/python3/dist-packages when it is built.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CUSPIDAL_ENGINE_MODULES cuspidal_engine cuspidal_io cuspidal_files cuspidal_elimination cuspidal_roots
    cuspidal_kinematics cuspidal_algebra)
file(WRITE ${CMAKE_BINARY_DIR}/generated/libcuspidal.cpp "// The engine's modules, linked whole into libcuspidal.\n")
add_library(cuspidal_shared SHARED ${CMAKE_BINARY_DIR}/generated/libcuspidal.cpp)
set(whole_archives)
foreach(m ${CUSPIDAL_ENGINE_MODULES})
  list(APPEND whole_archives $<TARGET_FILE:${m}>)
endforeach()
add_dependencies(cuspidal_shared ${CUSPIDAL_ENGINE_MODULES})
target_link_libraries(cuspidal_shared PRIVATE -Wl,--whole-archive ${whole_archives} -Wl,--no-whole-archive
                      PUBLIC cuspidal_deps)
set_target_properties(cuspidal_shared PROPERTIES OUTPUT_NAME cuspidal VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
install(TARGETS cuspidal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cuspidal_shared LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir algebra kinematics roots elimination apps/edges/files apps/edges/io apps/analyses/engine)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cuspidal/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
# What a consumer of the headers needs besides libcuspidal: FLINT/Arb/GMP (the headers use them).
set(CUSPIDAL_SYSTEM_INCLUDES "${FLINT_INCLUDE_DIR}/flint;${ARB_INCLUDE_DIR};${GMP_INCLUDE_DIR}")
set(CUSPIDAL_SYSTEM_LIBS "${ARB_LIBRARY};${FLINT_LIBRARY};${MPFR_LIBRARY};${GMPXX_LIBRARY};${GMP_LIBRARY}")
file(WRITE ${CMAKE_BINARY_DIR}/generated/cuspidalConfig.cmake.in [=[
# cuspidal's CMake package: find_package(cuspidal) gives the imported target cuspidal::cuspidal.
@PACKAGE_INIT@
if(NOT TARGET cuspidal::cuspidal)
  add_library(cuspidal::cuspidal SHARED IMPORTED)
  set_target_properties(cuspidal::cuspidal PROPERTIES
    IMPORTED_LOCATION "@PACKAGE_CMAKE_INSTALL_LIBDIR@/libcuspidal.so"
    INTERFACE_INCLUDE_DIRECTORIES "@PACKAGE_CMAKE_INSTALL_INCLUDEDIR@/cuspidal;@CUSPIDAL_SYSTEM_INCLUDES@"
    INTERFACE_LINK_LIBRARIES "@CUSPIDAL_SYSTEM_LIBS@"
    INTERFACE_COMPILE_FEATURES cxx_std_17)
endif()
]=])
configure_package_config_file(${CMAKE_BINARY_DIR}/generated/cuspidalConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/generated/cuspidalConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cuspidal
                              PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/cuspidalConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/cuspidalConfig.cmake ${CMAKE_BINARY_DIR}/generated/cuspidalConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cuspidal)
file(WRITE ${CMAKE_BINARY_DIR}/generated/cuspidal.pc.in [=[
prefix=@CMAKE_INSTALL_PREFIX@
libdir=${prefix}/@CMAKE_INSTALL_LIBDIR@
includedir=${prefix}/@CMAKE_INSTALL_INCLUDEDIR@

Name: cuspidal
Description: certified cusp points and singular curves of planar 3-RPR parallel manipulators
Version: @PROJECT_VERSION@
Cflags: -I${includedir}/cuspidal -I@FLINT_INCLUDE_DIR@/flint -std=c++17
Libs: -L${libdir} -Wl,-rpath,${libdir} -lcuspidal -lflint-arb -lflint -lmpfr -lgmpxx -lgmp
]=])
# The prefix is known only at install time: the .pc file is configured then.
install(CODE "
  set(CMAKE_INSTALL_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  set(FLINT_INCLUDE_DIR \"${FLINT_INCLUDE_DIR}\")
  configure_file(\"${CMAKE_BINARY_DIR}/generated/cuspidal.pc.in\" \"${CMAKE_BINARY_DIR}/generated/cuspidal.pc\" @ONLY)
  file(INSTALL \"${CMAKE_BINARY_DIR}/generated/cuspidal.pc\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
")
if(TARGET _cuspidal)
  install(TARGETS _cuspidal LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/cuspidal)
  install(FILES ${CMAKE_SOURCE_DIR}/apps/frontends/python/cuspidal/__init__.py
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/cuspidal)
endif()
