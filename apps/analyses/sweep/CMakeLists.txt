# The cusp count as a function of L1: the sweep algorithm, its outputs and figures.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_sweep ${SOURCES})
target_link_libraries(cuspidal_sweep PUBLIC cuspidal_engine cuspidal_curves cuspidal_plot)
