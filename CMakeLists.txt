# HARDSPHERE: hard-sphere granular dynamics as a LAMMPS plugin.
#
# Configure against LAMMPS 4 Feb 2025 (built with PLUGIN) and its matching src/ tree:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<lammps-prefix> -DLAMMPS_SOURCE_DIR=<lammps>/src
# tools/bootstrap.sh builds such a LAMMPS; tools/build.sh configures and builds against it.
cmake_minimum_required(VERSION 3.18)
project(hardsphere VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# LAMMPS 4 Feb 2025 exactly: an unversioned find_package would accept Debian 12's 2021 config.
find_package(LAMMPS 20250204 EXACT REQUIRED CONFIG)
set(LAMMPS_SOURCE_DIR "" CACHE PATH "src/ directory of the LAMMPS source matching the installed LAMMPS")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/lammpsplugin.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' must be the src/ directory of the "
    "LAMMPS 4Feb2025 source tree (it needs lammpsplugin.h and version.h)")
endif()
file(STRINGS "${LAMMPS_SOURCE_DIR}/version.h" _lmp_version REGEX "LAMMPS_VERSION")
if(NOT _lmp_version MATCHES "4 Feb 2025")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR has version '${_lmp_version}', expected 4 Feb 2025")
endif()
get_target_property(LAMMPS_DEFS LAMMPS::lammps INTERFACE_COMPILE_DEFINITIONS)
message(STATUS "LAMMPS ${LAMMPS_VERSION} from ${LAMMPS_DIR}; size flags: ${LAMMPS_DEFS}")

set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS CXX)

# LAMMPS-free kernels: event loop, contact times, impulses, cell grid
add_library(hskernels STATIC
  src/hs_shell_grid.cpp
  src/hs_event_queue.cpp
  src/hs_collision.cpp
  src/hs_contact.cpp
  src/hs_contact_solve.cpp
  src/hs_event_engine.cpp
  src/hs_msd.cpp
  src/hs_psi6.cpp
  src/hs_root.cpp
  src/hs_strings.cpp
  src/hs_gravity.cpp
  src/hs_trajectory.cpp
  src/hs_wall.cpp
  src/hs_wall_motion.cpp)
target_include_directories(hskernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# FFTW3 (double precision) for the all-origins MSD, the same library LAMMPS's KSPACE uses
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
target_include_directories(hskernels PRIVATE ${FFTW3_INCLUDE_DIR})
target_link_libraries(hskernels PUBLIC ${FFTW3_LIBRARY})
target_compile_options(hskernels PRIVATE -Wall -Wextra)
# The event loop's files with unrolled loops (GCC and Clang): about 6 % more collisions per
# second in the elastic-fluid benchmark, the same results to the last bit (no reordering of
# floating-point operations)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/hs_shell_grid.cpp src/hs_event_queue.cpp src/hs_collision.cpp
    src/hs_contact.cpp src/hs_event_engine.cpp src/hs_root.cpp src/hs_wall.cpp
    src/hs_wall_motion.cpp PROPERTIES COMPILE_OPTIONS -funroll-loops)
endif()

# The plugin: LAMMPS symbols come from the host lmp (or liblammps) that loads it.
add_library(hardsphereplugin MODULE
  src/hardsphereplugin.cpp
  src/pair_hardsphere.cpp
  src/fix_nve_hardsphere.cpp
  src/fix_wall_hardsphere.cpp
  src/compute_psi6_atom.cpp
  src/fix_gravity_tree.cpp
  src/fix_msd_origins.cpp
  src/fix_strings.cpp
  src/gather_group.cpp)
target_include_directories(hardsphereplugin PRIVATE ${LAMMPS_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(hardsphereplugin PRIVATE ${LAMMPS_DEFS} OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(hardsphereplugin PRIVATE hskernels MPI::MPI_CXX)
target_compile_options(hardsphereplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(hardsphereplugin PROPERTIES PREFIX "" SUFFIX ".so"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The offline analyser: the same analysis kernels on LAMMPS dumps and tracked-particle tables
add_executable(hsanalyse src/hsanalyse.cpp)
target_link_libraries(hsanalyse PRIVATE hskernels)
target_compile_options(hsanalyse PRIVATE -Wall -Wextra)

option(HARDSPHERE_TESTS "Build the tests" ON)
if(HARDSPHERE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(TARGETS hardsphereplugin LIBRARY DESTINATION lib/lammps/plugins)
install(TARGETS hsanalyse RUNTIME DESTINATION bin)
install(DIRECTORY potentials/ DESTINATION share/hardsphere/potentials)
