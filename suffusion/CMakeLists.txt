# The suffusion programme of the reference paper as an application of the engine: the
# order its stages must come in (a rule the coupler checks before a run) and its figures
# and tables (`cfddem analyse`).
add_library(cfddem_suffusion OBJECT programme_rules.cpp)
target_link_libraries(cfddem_suffusion PUBLIC cfddem_driver)
target_link_libraries(cfddem PRIVATE cfddem_suffusion)

configure_file(analyse.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_analyse.py COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
