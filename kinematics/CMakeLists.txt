file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_kinematics ${SOURCES})
target_link_libraries(cuspidal_kinematics PUBLIC cuspidal_algebra)
