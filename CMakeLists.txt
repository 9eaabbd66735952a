cmake_minimum_required(VERSION 3.20)
project(cfddem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# All executables land in one folder so the coupler finds its children beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Each application copies its Python module beside the tools at configure time
# (cfddem_app_*.py, which the tools load): one whose application has left the tree must
# not stay behind to be loaded.
file(GLOB stale_applications ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_app_*.py)
if(stale_applications)
  file(REMOVE ${stale_applications})
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Boost REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
# ZeroMQ by its library and header: pkg-config's flags for libzmq (an -isystem among them)
# came out differently on a first and a second configure, and every object was rebuilt.
find_library(ZMQ_LIBRARY NAMES zmq REQUIRED)
find_path(ZMQ_INCLUDE_DIR zmq.h REQUIRED)
add_library(zeromq INTERFACE)
target_link_libraries(zeromq INTERFACE ${ZMQ_LIBRARY})
target_include_directories(zeromq SYSTEM INTERFACE ${ZMQ_INCLUDE_DIR})
find_library(LIGGGHTS_LIBRARY NAMES liggghts REQUIRED)
find_path(LIGGGHTS_INCLUDE_DIR liggghts/library.h REQUIRED)

# Aggregates with default members are set partly on purpose; HDF5's C++ classes trip
# -Wdeprecated-copy in their own headers.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -Wno-deprecated-copy)

add_subdirectory(coupling)
add_subdirectory(dem_proc)
add_subdirectory(cfd_proc)
add_subdirectory(coupler)
add_subdirectory(suffusion)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
