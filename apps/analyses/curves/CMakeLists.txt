# Singular curves of a slice: tracing, regions labelled by direct kinematics, figures and files.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_curves ${SOURCES})
target_link_libraries(cuspidal_curves PUBLIC cuspidal_engine cuspidal_plot)
