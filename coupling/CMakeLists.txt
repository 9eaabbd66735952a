# The one library all three processes link: wire format, shared memory, transport,
# the case model and the physics models selected by name.
# The models chosen by name (drag laws, servo controllers, fluid solvers) register themselves from their
# own files, which nothing refers to: every program takes the whole archive, or the
# linker would leave them out. Every file in src/models/drag/, servo/ and fluid/ is one.
file(GLOB models CONFIGURE_DEPENDS src/models/drag/*.cpp src/models/servo/*.cpp src/models/fluid/*.cpp)
add_library(cfddem_models STATIC src/models/drag.cpp src/models/servo.cpp src/models/fluid_solvers.cpp ${models})
target_include_directories(cfddem_models PUBLIC include)
target_link_libraries(cfddem_models PUBLIC nlohmann_json::nlohmann_json fmt::fmt)

add_library(cfddem_coupling STATIC
  src/wire/protocol.cpp
  src/wire/observables.cpp
  src/wire/segment.cpp
  src/wire/channel.cpp
  src/wire/curve.cpp
  src/case/case.cpp
  src/case/dem.cpp
  src/case/fluid.cpp
  src/case/named_model.cpp
  src/case/stage.cpp
  src/case/stability.cpp
  src/case/stage_sections.cpp
  src/case/neighbour_bins.cpp
  src/case/geometry.cpp
)
target_include_directories(cfddem_coupling PUBLIC include)
target_link_libraries(cfddem_coupling PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,cfddem_models>"
  CLI11::CLI11 Boost::boost zeromq yaml-cpp nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog rt pthread)

# The MPI side of processes that run on several ranks, and every child's start-up and
# serve loop; the coupler does not link it.
add_library(cfddem_ranks STATIC src/processes/ranks.cpp src/processes/child.cpp)
target_include_directories(cfddem_ranks PUBLIC include)
target_link_libraries(cfddem_ranks PUBLIC cfddem_coupling MPI::MPI_CXX)
