# Batch verification: records in and out, resume, shards, the generator, the worker runner;
# design records take the classification over L1 of apps/analyses/sweep.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cuspidal_batch ${SOURCES})
target_link_libraries(cuspidal_batch PUBLIC cuspidal_engine cuspidal_sweep)
