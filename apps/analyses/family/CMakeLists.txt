# Families of designs: one parameter over exact values, each member classified over L1 (a row),
# rows appended to a resumable output; the summary and the map.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_family ${SOURCES})
target_link_libraries(cuspidal_family PUBLIC cuspidal_sweep cuspidal_batch cuspidal_plot)
