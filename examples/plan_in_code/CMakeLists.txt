# A program using the installed karc package (docs/library.md):
#   cmake -S examples/plan_in_code -B build/example -DCMAKE_PREFIX_PATH=<karc's install prefix>
cmake_minimum_required(VERSION 3.22)
project(plan_in_code LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(karc REQUIRED)
add_executable(plan_in_code main.cpp)
target_link_libraries(plan_in_code PRIVATE karc::karc)
