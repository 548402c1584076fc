# The file system at the edge: bounded reading, checked and safe writing (files.hpp).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_files ${SOURCES})
target_link_libraries(cuspidal_files PUBLIC cuspidal_algebra)
