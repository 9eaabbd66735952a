# The one library all three processes link: wire format, shared memory, transport,
# the case model and the physics models selected by name.
add_library(cfddem_coupling STATIC
  src/protocol.cpp
  src/observables.cpp
  src/segment.cpp
  src/channel.cpp
  src/case.cpp
  src/drag_laws.cpp
  src/drag/di_felice.cpp
  src/stability.cpp
  src/geometry.cpp
  src/servo_laws.cpp
  src/servo/adaptive.cpp
)
target_include_directories(cfddem_coupling PUBLIC include)
target_link_libraries(cfddem_coupling PUBLIC
  CLI11::CLI11 Boost::boost zeromq yaml-cpp nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog rt pthread)

# The MPI side of processes that run on several ranks; the coupler does not link it.
add_library(cfddem_ranks STATIC src/ranks.cpp)
target_include_directories(cfddem_ranks PUBLIC include)
target_link_libraries(cfddem_ranks PUBLIC cfddem_coupling MPI::MPI_CXX)
