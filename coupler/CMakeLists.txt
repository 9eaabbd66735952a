# coupler: the `cfddem` executable users run.
add_library(cfddem_driver STATIC commands.cpp coupled_run.cpp stage_plan.cpp stage_checkpoint.cpp peers.cpp
            watchdog.cpp stop_signals.cpp child_process.cpp results.cpp snapshots.cpp run_folder.cpp wall_control.cpp
            specimen.cpp live_line.cpp)
target_include_directories(cfddem_driver PUBLIC .)
target_link_libraries(cfddem_driver PUBLIC cfddem_coupling ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(cfddem_driver PUBLIC ${HDF5_INCLUDE_DIRS})

add_executable(cfddem main.cpp)
target_link_libraries(cfddem PRIVATE cfddem_driver)

# The subcommands written in Python run beside cfddem (`cfddem render`, `sweep`, `campaign`, `analyse`) and the module they share (runs).
foreach(script render sweep campaign analyse runs)
  configure_file(${script}.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_${script}.py COPYONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
