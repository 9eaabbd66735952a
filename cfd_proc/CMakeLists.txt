# cfd_proc: fluid solvers behind one protocol, one executable each (cfd_<name>).
add_library(cfd_common STATIC common/serve.cpp common/particle_map.cpp common/particle_coupling.cpp
            common/field_report.cpp common/state_file.cpp common/grid_solver.cpp)
target_include_directories(cfd_common PUBLIC common)
target_link_libraries(cfd_common PUBLIC cfddem_coupling cfddem_ranks Eigen3::Eigen)

add_executable(cfd_native native/main.cpp native/native_solver.cpp)
target_link_libraries(cfd_native PRIVATE cfd_common)

include(openfoam/openfoam.cmake)
