# A downstream project: find the installed fuzzymotion and use the generated
# types and the participant factory.
cmake_minimum_required(VERSION 3.25)
project(fzm_consumer LANGUAGES CXX)
find_package(fuzzymotion REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fuzzymotion::fzm_dds)
