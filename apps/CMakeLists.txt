# The front end, one CMake target per module; dependencies point one way:
#   python -> cli -> {sweep, path, batch, curves} -> engine -> io -> files
#   curves, sweep, path -> plot -> files ; path -> curves
# Nothing below apps/cli knows flags, exit codes, the terminal or signals.
add_subdirectory(files)
add_subdirectory(io)
add_subdirectory(plot)
add_subdirectory(engine)
add_subdirectory(curves)
add_subdirectory(sweep)
add_subdirectory(path)
add_subdirectory(batch)
add_subdirectory(cli)
add_subdirectory(python)
