file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_elimination ${SOURCES})
target_link_libraries(cuspidal_elimination PUBLIC cuspidal_kinematics cuspidal_roots)
