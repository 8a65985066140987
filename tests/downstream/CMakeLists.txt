# A tiny downstream project: proves find_package(vantage) works from an install tree.
cmake_minimum_required(VERSION 3.25)
project(vantage_downstream LANGUAGES CXX)
find_package(vantage REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE vantage::core vantage::solvers)
