file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_mode_change ${SOURCES})
target_link_libraries(cuspidal_mode_change PUBLIC cuspidal_path cuspidal_engine)
