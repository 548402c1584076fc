# The analyses, each a library: one slice, the curves, the count over L1, paths, batches.
add_subdirectory(engine)
add_subdirectory(curves)
add_subdirectory(sweep)
add_subdirectory(path)
add_subdirectory(batch)
add_subdirectory(mode_change)
