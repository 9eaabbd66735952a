find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests
  unit/test_case.cpp
  unit/test_drag.cpp
  unit/test_segment.cpp
  unit/test_channel.cpp
  unit/test_particle_map.cpp
  unit/test_servo.cpp
  unit/test_geometry.cpp
  unit/test_constrictions.cpp
)
# The case reader with the stage actions that read their own stage sections (the
# engine's and suffusion's).
target_link_libraries(unit_tests PRIVATE cfddem_driver cfddem_suffusion cfd_common GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE CFDDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(unit_tests)

# The coupler's own logic, without processes.
add_executable(coupler_tests unit/test_coupler.cpp)
target_link_libraries(coupler_tests PRIVATE cfddem_driver cfddem_suffusion GTest::gtest_main)
target_compile_definitions(coupler_tests PRIVATE CFDDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(coupler_tests)

# dem_proc as a real process, driven through the protocol.
add_executable(dem_proc_tests unit/test_dem_proc.cpp)
target_link_libraries(dem_proc_tests PRIVATE cfddem_driver GTest::gtest_main)
target_compile_definitions(dem_proc_tests PRIVATE CFDDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           CFDDEM_DEM_PROC="$<TARGET_FILE:dem_proc>")
add_dependencies(dem_proc_tests dem_proc)
gtest_discover_tests(dem_proc_tests PROPERTIES TIMEOUT 120)

# A peer without the run's keys, for the transport test.
add_executable(stranger tools/stranger.cpp)
target_link_libraries(stranger PRIVATE cfddem_coupling)

# Integration tests: real dem_proc, cfd_native or cfd_openfoam and coupler processes, driven through
# the cfddem command line and checked against physics in Python (Debian's python3).
set(CFDDEM_PYTHON /usr/bin/python3)
# The tests import this checkout's results package, whichever checkout the machine's .pth names.
set(CHECKOUT_PACKAGE "PYTHONPATH=${CMAKE_SOURCE_DIR}/python")
function(integration_test name script)
  add_test(NAME ${name}
           COMMAND ${CFDDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script}
                   --cfddem $<TARGET_FILE:cfddem> --root ${CMAKE_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/runs/${name} ${ARGN})
  # Runs write no HTML report (cfddem report) unless the test is about it.
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "CFDDEM_REPORT=off;${CHECKOUT_PACKAGE}")
endfunction()

integration_test(settling_implicit settling.py --treatment implicit)
integration_test(settling_explicit settling.py --treatment explicit)
integration_test(packed_bed packed_bed.py)
integration_test(walled_bed walled_bed.py)
integration_test(fine_settling fine_settling.py)
integration_test(fluidisation fluidisation.py)
integration_test(triaxial triaxial.py)
integration_test(screen screen.py)
integration_test(prepared_specimen prepared_specimen.py)
integration_test(segregation segregation.py)
integration_test(target_void_ratio target_void_ratio.py)
integration_test(seepage_setups seepage_setups.py)
integration_test(programme programme.py)
integration_test(resume resume.py)
integration_test(damaged_results damaged_results.py)
integration_test(chaos chaos.py)
integration_test(bad_input bad_input.py)
integration_test(hostile_input hostile_input.py)
integration_test(killed_child killed_child.py)
integration_test(external_faults external_faults.py)
# Mounts a small tmpfs; reports itself skipped where the machine does not allow it.
integration_test(full_disk full_disk.py)
set_tests_properties(full_disk PROPERTIES SKIP_RETURN_CODE 77)
# The same scenes with the OpenFOAM solver, and the two solvers compared.
integration_test(settling_implicit_openfoam settling.py --treatment implicit --solver openfoam)
integration_test(settling_explicit_openfoam settling.py --treatment explicit --solver openfoam)
integration_test(packed_bed_openfoam packed_bed.py --solver openfoam)
integration_test(walled_bed_openfoam walled_bed.py --solver openfoam)
integration_test(fine_settling_openfoam fine_settling.py --solver openfoam)
integration_test(fluidisation_openfoam fluidisation.py --solver openfoam)
integration_test(solver_swap solver_swap.py)
integration_test(openfoam_error openfoam_error.py)
integration_test(snapshots snapshots.py)
integration_test(sweep sweep.py)
integration_test(stability stability.py)
integration_test(campaign campaign.py)
integration_test(results_package results_package.py)
integration_test(report report.py)
integration_test(notebook notebook.py)
# A single-node Slurm started by the test (scripts/packages-test.txt, installed by run_tests.sh).
integration_test(slurm slurm.py)
integration_test(transport transport.py)
integration_test(parallel parallel.py)
integration_test(parallel_fluid parallel_fluid.py)
set_tests_properties(parallel parallel_fluid PROPERTIES PROCESSORS 2)
# Without the rights to make network namespaces it says its two-host part was skipped and passes on the rest.
set_tests_properties(sweep seepage_setups PROPERTIES PROCESSORS 2)
set_tests_properties(campaign PROPERTIES TIMEOUT 900 PROCESSORS 2)
# The quick specimen generated and prepared once; the programme and the campaign start from it.
set_tests_properties(prepared_specimen PROPERTIES FIXTURES_SETUP quick_prepared)
set_tests_properties(programme campaign slurm target_void_ratio seepage_setups damaged_results chaos
                     PROPERTIES FIXTURES_REQUIRED quick_prepared)
# Its array's tasks ask for two CPUs each, so on this node they run one at a time, and
# each coupled run keeps about one core busy (the DEM and the fluid take turns).
set_tests_properties(slurm PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
set_tests_properties(programme PROPERTIES FIXTURES_SETUP programme_runs)
set_tests_properties(snapshots results_package report notebook PROPERTIES FIXTURES_REQUIRED programme_runs)
# The runs of these write their reports, as a user's do: the report test reads the programme's.
set_tests_properties(programme campaign PROPERTIES ENVIRONMENT "CFDDEM_REPORT=on;${CHECKOUT_PACKAGE}")
set_tests_properties(report PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(packed_bed packed_bed_openfoam settling_implicit settling_implicit_openfoam
                     PROPERTIES FIXTURES_SETUP solver_runs)
set_tests_properties(solver_swap PROPERTIES FIXTURES_REQUIRED solver_runs)
# Three runs of the quick specimen, two at a time.
set_tests_properties(programme PROPERTIES TIMEOUT 900 PROCESSORS 2)
# The second README command right after the first rebuilds nothing.
add_test(NAME build_once COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_once.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(build_once PROPERTIES SKIP_RETURN_CODE 77)
