# The suffusion programme of the reference paper as an application of the engine: its
# stage actions (actions/: seepage, the erosion and fines records, the end of erosion, the
# triaxial test's measures), the order its stages must come in (a rule the coupler checks
# before a run), its figures and tables (`cfddem analyse`, commands.cpp), and what the
# engine's sweep, campaign, render and report show of it (app/). Every file in actions/
# and app/ registers itself, as the engine's do.
file(GLOB suffusion_actions CONFIGURE_DEPENDS actions/*.cpp)
# The skeleton's throats (constrictions.cpp) take CGAL's Delaunay tetrahedralisation.
find_package(CGAL REQUIRED)
add_library(cfddem_suffusion OBJECT programme_rules.cpp commands.cpp fines.cpp constrictions.cpp ${suffusion_actions})
target_include_directories(cfddem_suffusion PUBLIC .)
target_link_libraries(cfddem_suffusion PUBLIC cfddem_driver CGAL::CGAL)
target_link_libraries(cfddem PRIVATE cfddem_suffusion)

configure_file(analyse.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_analyse.py COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# Its part in the engine's Python tools (cfddem.applications), a module per kind in app/:
# what a sweep compares, what render draws and report shows, what a campaign analyses.
# The tools load every cfddem_app_*.py beside them: adding one is adding a file.
file(GLOB application_modules CONFIGURE_DEPENDS app/*.py)
foreach(module ${application_modules})
  get_filename_component(stem ${module} NAME_WE)
  configure_file(${module} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/cfddem_app_suffusion_${stem}.py COPYONLY)
endforeach()
