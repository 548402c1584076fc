# The command line: flags, exit codes, the terminal, progress and SIGINT; one file per
# sub-command (cmd_*.cpp). The only module that knows about any of these.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(cuspidal_cli ${SOURCES})
find_package(CLI11 2.1 REQUIRED)
target_link_libraries(cuspidal_cli PUBLIC cuspidal_family cuspidal_sweep cuspidal_path cuspidal_mode_change cuspidal_batch cuspidal_curves cuspidal_engine CLI11::CLI11)

add_executable(cuspidal main.cpp)
target_link_libraries(cuspidal cuspidal_cli)
target_compile_definitions(cuspidal PRIVATE CUSPIDAL_VERSION="${PROJECT_VERSION}")
