# The certified slice pipeline (compute_cusps) and its report writers.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_engine ${SOURCES})
target_link_libraries(cuspidal_engine PUBLIC cuspidal_elimination cuspidal_roots cuspidal_io)
