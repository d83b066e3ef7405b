# A project outside wbmo that uses the installed package (tests/install/relocated_test.sh).
cmake_minimum_required(VERSION 3.25)
project(wbmo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(wbmo 0.1 REQUIRED)
add_executable(wbmo_consumer main.cc)
target_link_libraries(wbmo_consumer PRIVATE wbmo::wbmo)
