add_library(cuspidal_algebra exact_number.cpp bivariate.cpp half_angle.cpp leg_polynomial.cpp zw_poly.cpp)
target_link_libraries(cuspidal_algebra PUBLIC cuspidal_deps)
