# Non-singular assembly-mode changing paths: planning on the pose grid, certified tracking, figures.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_path ${SOURCES})
target_link_libraries(cuspidal_path PUBLIC cuspidal_curves cuspidal_engine cuspidal_plot)
