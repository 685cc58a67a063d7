# A project that uses an installed sliver: cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.25)
project(sliver_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sliver REQUIRED)
add_executable(consumer main.cpp)
# Interval code needs the rounding mode honoured by the compiler (as in sliver's own build).
target_compile_options(consumer PRIVATE -frounding-math)
target_link_libraries(consumer PRIVATE sliver::verify sliver::synthesis)
