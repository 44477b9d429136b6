# A project outside the tree that uses an installed mocapdb the way a user would.
cmake_minimum_required(VERSION 3.25)
project(mocapdb_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mocapdb REQUIRED)
add_executable(example example.cc)
target_link_libraries(example PRIVATE mocapdb::mocapdb)
