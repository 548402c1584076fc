file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_roots ${SOURCES})
target_link_libraries(cuspidal_roots PUBLIC cuspidal_kinematics)
