# The front ends: the command line (cuspidal) and the Python module around it.
add_subdirectory(cli)
add_subdirectory(python)
