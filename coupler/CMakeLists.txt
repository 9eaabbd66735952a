# coupler: the `cfddem` executable users run.
# An object library: the stage actions register themselves from their own files, which
# nothing else refers to, so they must not be left out the way a static library's unused
# members are. Every file in actions/ is one: adding a stage action is adding a file.
file(GLOB stage_actions CONFIGURE_DEPENDS actions/*.cpp)
add_library(cfddem_driver OBJECT commands.cpp coupled_run.cpp stage_plan.cpp stage_checkpoint.cpp peers.cpp
            watchdog.cpp stop_signals.cpp stage_action.cpp case_rules.cpp child_process.cpp results.cpp
            results_salvage.cpp snapshots.cpp run_folder.cpp specimen.cpp live_line.cpp start_from.cpp cost_estimate.cpp ${stage_actions})
target_include_directories(cfddem_driver PUBLIC .)
# The Python subcommands import this checkout's results package (exec_script).
target_compile_definitions(cfddem_driver PRIVATE CFDDEM_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python")
target_link_libraries(cfddem_driver PUBLIC cfddem_coupling ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(cfddem_driver PUBLIC ${HDF5_INCLUDE_DIRS})

add_executable(cfddem main.cpp)
target_link_libraries(cfddem PRIVATE cfddem_driver)

# The subcommands written in Python run beside cfddem (`cfddem render`, `report`, `sweep`, `campaign`; `analyse` is
# suffusion/'s) and the module they share (runs).
foreach(script render report sweep campaign runs)
  configure_file(${script}.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_${script}.py COPYONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
