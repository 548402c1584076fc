# The one figure back end (Cairo: SVG and PNG) used by every figure of the project.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_plot ${SOURCES})
target_link_libraries(cuspidal_plot PUBLIC cuspidal_deps)
if(CAIRO_FOUND)
  target_link_libraries(cuspidal_plot PUBLIC PkgConfig::CAIRO)
  target_compile_definitions(cuspidal_plot PUBLIC CUSPIDAL_HAVE_CAIRO=1)
endif()
