# A program outside the project that uses an installed cuspidal through its CMake package.
cmake_minimum_required(VERSION 3.18)
project(cuspidal_consumer LANGUAGES CXX)
find_package(cuspidal 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer cuspidal::cuspidal)
