# cfd_openfoam links Debian's OpenFOAM v1912 libraries. Debian ships OpenFOAM's headers
# only in its source package, so they are fetched once into the build tree (see
# scripts/openfoam_headers.sh); with FOAM_SRC set (a user's own OpenFOAM, its bashrc
# sourced) that installation's headers and libraries are used instead. Without headers
# everything else still builds, and a case asking for `openfoam` is told why it is missing.
if(DEFINED ENV{FOAM_SRC})
  set(foam_src $ENV{FOAM_SRC})
  set(foam_project_dir $ENV{WM_PROJECT_DIR})
  set(foam_lib_hints $ENV{FOAM_LIBBIN})
else()
  set(foam_src ${CMAKE_BINARY_DIR}/openfoam-headers/src)
  set(foam_project_dir /usr/share/openfoam)
  set(foam_lib_hints /usr/lib)
  execute_process(COMMAND ${CMAKE_SOURCE_DIR}/scripts/openfoam_headers.sh ${CMAKE_BINARY_DIR}/openfoam-headers
                  RESULT_VARIABLE foam_fetch ERROR_VARIABLE foam_fetch_error)
  if(NOT foam_fetch EQUAL 0)
    message(WARNING "cfd_openfoam is not built: OpenFOAM's headers could not be fetched.\n${foam_fetch_error}")
    return()
  endif()
endif()

set(foam_libraries)
foreach(lib finiteVolume meshTools OpenFOAM)
  find_library(FOAM_${lib}_LIBRARY NAMES ${lib} HINTS ${foam_lib_hints})
  if(NOT FOAM_${lib}_LIBRARY)
    message(WARNING "cfd_openfoam is not built: lib${lib}.so not found (Debian package libopenfoam).")
    return()
  endif()
  list(APPEND foam_libraries ${FOAM_${lib}_LIBRARY})
endforeach()

add_executable(cfd_openfoam openfoam/launcher.cpp)
target_compile_definitions(cfd_openfoam PRIVATE CFDDEM_FOAM_PROJECT_DIR="${foam_project_dir}")

add_executable(cfd_openfoam_solver openfoam/main.cpp openfoam/openfoam_solver.cpp openfoam/foam_case.cpp)
add_dependencies(cfd_openfoam cfd_openfoam_solver)
# SYSTEM: OpenFOAM's own headers are not held to this project's warnings.
target_include_directories(cfd_openfoam_solver SYSTEM PRIVATE ${foam_src}/OpenFOAM/lnInclude
                           ${foam_src}/finiteVolume/lnInclude ${foam_src}/meshTools/lnInclude
                           ${foam_src}/OSspecific/POSIX/lnInclude)
target_compile_definitions(cfd_openfoam_solver PRIVATE OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32 NoRepository)
target_compile_options(cfd_openfoam_solver PRIVATE -ftemplate-depth-100)
# OpenFOAM's models register themselves when their library loads: keep every library, and
# resolve what they need themselves (libPstream) through them.
target_link_options(cfd_openfoam_solver PRIVATE "LINKER:--no-as-needed" "LINKER:--copy-dt-needed-entries")
target_link_libraries(cfd_openfoam_solver PRIVATE cfd_common ${foam_libraries} dl)
