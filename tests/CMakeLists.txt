find_package(Catch2 REQUIRED)
include(Catch)

# Unit and property tests, linked per layer: a test file that includes no apps/ header is a test
# of the core (algebra, kinematics, roots, elimination) and links the core libraries only
# (cuspidal_core_tests); the others link the command line (cuspidal_tests). Each TEST_CASE
# becomes its own ctest entry (so ctest -j runs them in parallel).
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/independent/*.cpp)
set(CORE_TEST_SOURCES)
set(APP_TEST_SOURCES)
foreach(f ${TEST_SOURCES})
  file(STRINGS ${f} app_includes REGEX "^#include \"apps/")
  if(app_includes)
    list(APPEND APP_TEST_SOURCES ${f})
  else()
    list(APPEND CORE_TEST_SOURCES ${f})
  endif()
endforeach()
add_executable(cuspidal_core_tests catch_main.cpp ${CORE_TEST_SOURCES})
target_link_libraries(cuspidal_core_tests cuspidal_elimination Catch2::Catch2)
add_executable(cuspidal_tests catch_main.cpp ${APP_TEST_SOURCES})
target_link_libraries(cuspidal_tests cuspidal_cli Catch2::Catch2)
# CGAL (header-only here) is the independent implementation the resultant is checked against.
find_package(CGAL QUIET)
foreach(t cuspidal_core_tests cuspidal_tests)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(CGAL_FOUND)
    target_link_libraries(${t} CGAL::CGAL)
    target_compile_definitions(${t} PRIVATE CUSPIDAL_HAVE_CGAL=1)
  endif()
  catch_discover_tests(${t} PROPERTIES ENVIRONMENT "CUSPIDAL_BIN=$<TARGET_FILE:cuspidal>")
  # ctest's discovery splits a name at ';' into entries that match nothing and pass: none allowed.
  add_test(NAME ${t}_names COMMAND bash -c "! $<TARGET_FILE:${t}> --list-test-names-only | grep -n ';'")
endforeach()

# The parsers' fuzz targets: replayed over their seed corpus everywhere, fuzzed with libFuzzer
# in a -DCUSPIDAL_FUZZ=ON build (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# Command-line contract tests: every tests/cli/*.sh runs against the built binary.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${CLI_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${t} $<TARGET_FILE:cuspidal> ${CMAKE_SOURCE_DIR})
endforeach()

# The cluster recipes of docs/batch.md (scripts/cluster/) run for real: a one-node Slurm started
# by the test (root, packages slurmctld slurmd slurm-client munge) and GNU parallel (parallel).
# Label `cluster`; status 77 (skipped) without the packages or, for Slurm, without root.
foreach(name slurm_array parallel_shards parallel_designs)
  add_test(NAME cluster_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/${name}.sh
                                        $<TARGET_FILE:cuspidal> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cluster_${name} PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# The module layering (docs/architecture.md): includes point one way, nothing loose in apps/.
add_test(NAME layout_layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layering.sh ${CMAKE_SOURCE_DIR})

# The Python module (apps/frontends/python): its pytest suite and the docs' example, with the module built
# into build/python. Only when the module is built (pybind11 present).
if(TARGET _cuspidal)
  add_test(NAME python_module COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python_docs_example
           COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_SOURCE_DIR}/docs/examples/fig2_singular_curves.py
                   ${CMAKE_CURRENT_BINARY_DIR}/python_fig2.png)
  set_tests_properties(python_module python_docs_example PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg;CUSPIDAL_BIN=$<TARGET_FILE:cuspidal>")
endif()

# An installed prefix used by a program outside the project (CMake package and pkg-config).
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${CMAKE_BINARY_DIR}
                                       ${CMAKE_SOURCE_DIR})

if(CUSPIDAL_SANITIZE)
  # The project's own programs carry the sanitizers' defaults (CMakeLists.txt: leak detection on,
  # the suppressions of tests/sanitizer/lsan.supp). The scripts learn that they run an
  # instrumented binary (CUSPIDAL_SANITIZED): an address-space limit (--memory-limit) cannot
  # hold AddressSanitizer's shadow memory, so they expect an error line there, not its text.
  get_property(script_tests DIRECTORY PROPERTY TESTS)
  foreach(t ${script_tests})
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "CUSPIDAL_SANITIZED=1")
  endforeach()
  # Programs that are not ours load our instrumented libraries: the Python interpreter (the
  # sanitizer runtime preloaded; the interpreter's own memory at exit is not leak-checked, the
  # module's code is still checked for every other error) and the installed consumer (built
  # without the runtime, which then need not come first).
  if(TARGET _cuspidal)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_lib OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_lib OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_tests_properties(python_module python_docs_example PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg;CUSPIDAL_BIN=$<TARGET_FILE:cuspidal>;LD_PRELOAD=${asan_lib} ${ubsan_lib};ASAN_OPTIONS=detect_leaks=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
  set_tests_properties(install_consumer PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:verify_asan_link_order=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/lsan.supp")
endif()
