# The one figure back end (SVG written here; PNG on Cairo, loaded at run time by this target) used by every
# figure of the project; other modules ask plot::available().
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_plot ${SOURCES})
target_link_libraries(cuspidal_plot PUBLIC cuspidal_deps PRIVATE cuspidal_files)
if(CAIRO_FOUND)
  # Cairo's headers only: the library is loaded at the first PNG (cairo_canvas.cpp), not linked.
  target_include_directories(cuspidal_plot PRIVATE ${CAIRO_INCLUDE_DIRS})
  target_link_libraries(cuspidal_plot PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(cuspidal_plot PRIVATE CUSPIDAL_HAVE_CAIRO=1)
endif()
