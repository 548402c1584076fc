# The analyses, each a library: one slice, the curves, the count over L1, paths, batches, mode
# changes within joint limits, families.
add_subdirectory(engine)
add_subdirectory(curves)
add_subdirectory(sweep)
add_subdirectory(path)
add_subdirectory(batch)
add_subdirectory(mode_change)
add_subdirectory(family)
