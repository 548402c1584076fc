add_library(cuspidal_roots arb_util.cpp fiber.cpp configuration.cpp)
target_link_libraries(cuspidal_roots PUBLIC cuspidal_kinematics)
