file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_algebra ${SOURCES})
target_link_libraries(cuspidal_algebra PUBLIC cuspidal_deps)
