# dem_proc: LIGGGHTS (Debian's libliggghts) behind the coupling protocol.
add_executable(dem_proc main.cpp dem_session.cpp liggghts_script.cpp contacts.cpp packing.cpp)
target_include_directories(dem_proc PRIVATE ${LIGGGHTS_INCLUDE_DIR} ${LIGGGHTS_INCLUDE_DIR}/liggghts)
target_link_libraries(dem_proc PRIVATE cfddem_coupling cfddem_ranks ${LIGGGHTS_LIBRARY})
