# The edges: the file system, JSON and geometry input, figures.
add_subdirectory(files)
add_subdirectory(io)
add_subdirectory(plot)
