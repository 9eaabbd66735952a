# The suffusion programme of the reference paper as an application of the engine: the
# order its stages must come in (a rule the coupler checks before a run) and its figures
# and tables (`cfddem analyse`), and what the engine's sweep and campaign report of it (app.py).
add_library(cfddem_suffusion OBJECT programme_rules.cpp)
target_link_libraries(cfddem_suffusion PUBLIC cfddem_driver)
target_link_libraries(cfddem PRIVATE cfddem_suffusion)

configure_file(analyse.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_analyse.py COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# Its part in the engine's Python tools (cfddem.applications): what a sweep compares and
# what a campaign analyses; the tools load every cfddem_app_*.py beside them.
configure_file(app.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_app_suffusion.py COPYONLY)
