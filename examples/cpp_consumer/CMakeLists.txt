# A separate project that uses the installed hybridtrav C++ package and nothing else: it must
# configure and link without any PCL, VTK or OpenCV lookup.
cmake_minimum_required(VERSION 3.18)
project(hybridtrav_cpp_consumer LANGUAGES CXX)
find_package(hybridtrav 0.1 REQUIRED)
add_executable(cpp_consumer main.cpp)
target_link_libraries(cpp_consumer PRIVATE hybridtrav::core)
