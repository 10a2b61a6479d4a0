# A project outside phasemesh's tree that uses the installed package.
cmake_minimum_required(VERSION 3.16)
project(phasemesh_consumer LANGUAGES CXX)
find_package(phasemesh 0.1 REQUIRED COMPONENTS io relax)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE phasemesh::io phasemesh::relax)
