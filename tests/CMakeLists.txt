find_package(GTest REQUIRED)
include(GoogleTest)

# LAMMPS-free kernel tests
add_executable(test_kernels unit/test_collision.cpp unit/test_contact.cpp unit/test_engine.cpp
  unit/test_contact_solve.cpp
  unit/test_wall.cpp unit/test_psi6.cpp unit/test_msd.cpp
  unit/test_strings.cpp unit/test_trajectory.cpp unit/test_gravity.cpp unit/test_shell_grid.cpp
  unit/test_small_list.cpp
  unit/test_event_queue.cpp)
target_link_libraries(test_kernels PRIVATE hskernels GTest::gtest GTest::gtest_main)
target_compile_definitions(test_kernels PRIVATE HARDSPHERE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_kernels DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Style tests: a LAMMPS instance through the C++ API, the built plugin loaded with "plugin load"
add_executable(test_styles lammps/main.cpp lammps/test_pair_hardsphere.cpp
  lammps/test_fix_nve_hardsphere.cpp lammps/test_fix_wall_hardsphere.cpp
  lammps/test_compute_psi6_atom.cpp lammps/test_fix_msd_origins.cpp lammps/test_fix_strings.cpp
  lammps/test_fix_gravity_tree.cpp lammps/test_parallel_domain.cpp lammps/test_contacts.cpp)
target_include_directories(test_styles PRIVATE ${LAMMPS_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/lammps)
target_compile_definitions(test_styles PRIVATE ${LAMMPS_DEFS} OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX
  HARDSPHERE_PLUGIN="$<TARGET_FILE:hardsphereplugin>"
  HARDSPHERE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_styles PRIVATE LAMMPS::lammps MPI::MPI_CXX GTest::gtest)
add_dependencies(test_styles hardsphereplugin)
gtest_discover_tests(test_styles DISCOVERY_TIMEOUT 60 PROPERTIES LABELS styles)

# The same style tests on 2 and 4 ranks
set(MPIRUN_FLAGS --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE _uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(_uid STREQUAL "0")
  list(APPEND MPIRUN_FLAGS --allow-run-as-root)
endif()
foreach(np 2 4)
  add_test(NAME mpi${np}_styles
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIRUN_FLAGS}
      $<TARGET_FILE:test_styles> --gtest_filter=-*Serial*)
  set_tests_properties(mpi${np}_styles PROPERTIES LABELS mpi TIMEOUT 900
    ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()

# parallel domain mode must give the same result on 8 ranks too (oversubscribed)
add_test(NAME mpi8_domain
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 8 ${MPIRUN_FLAGS}
    $<TARGET_FILE:test_styles> --gtest_filter=Domain*:Balance*)
set_tests_properties(mpi8_domain PROPERTIES LABELS mpi TIMEOUT 600
  ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")

# Examples whose printed result is checked against the prediction it states
add_test(NAME example_vibrated_ball
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/vibrated_ball in.vibrated_ball
    "/cos\\(impact phase\\)/ { m = \$5 + 0; p = \$7 + 0; found = 1 }
     /impacts in/ { n = \$2; per = \$5 }
     END { if (!found || (m - p) > 1e-4 || (p - m) > 1e-4 || n < per - 1 || n > per + 1) exit 1 }")
set_tests_properties(example_vibrated_ball PROPERTIES LABELS examples TIMEOUT 300)

# A pour that comes to rest on enduring contacts (contact yes): no event at rest, the floor
# carries the weight, nothing sinks, no guard, energy kept; the translational energy left is that
# of a sphere or two that still roll freely on the floor (no rolling resistance in the model)
add_test(NAME example_pour
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/pour in.pour
    "/^events in the last/ { ev = \$7 + 0; f1 = 1 }
     /^floor force/ { ff = \$3 + 0; w = \$5 + 0; f2 = 1 }
     /^lowest sphere/ { low = \$7 + 0 }
     /^kinetic energy per sphere/ { ke = \$5 + 0 }
     /^guards:/ { g = \$3 + \$5 + \$7; f3 = 1 }
     /^energy balance drift/ { dr = \$9 + 0 }
     END { if (!f1 || !f2 || !f3 || ev != 0 || ff - w > 1e-6 || w - ff > 1e-6 || low > 1e-9 ||
               ke > 1e-12 || g != 0 || dr > 1e-9 || dr < -1e-9) exit 1 }")
set_tests_properties(example_pour PROPERTIES LABELS examples TIMEOUT 300)

# The silo's FILL: lines (both decks): floor + wall = weight, at rest; the floor's shares
set(SILO_FILLS "/^FILL:/ { n = \$3 + 0; s = (\$4 + \$5) / n; if (s < 0.995 || s > 1.005 || \$7 > 1e-5 * n) bad = 1;
                share[++k] = \$4 / n }")
# The silo (Janssen), three batches of 36: each comes to rest on the sinking floor (kinetic
# energy below 1e-5 per sphere), floor and wall carry the weight (averaged over a unit of time
# at rest, to 0.5 %: 1e-4 to 1e-3 measured), the floor's share falls as the fill grows (0.98,
# 0.83, 0.75 measured), no guard
add_test(NAME example_silo
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/silo in.silo
    "${SILO_FILLS}
     /^SILO:/ { g = \$13 + 0; f = 1 }
     END { if (!f || bad || k != 3 || g != 0 || !(share[2] < share[1]) || !(share[3] < share[2]) ||
               !(share[3] < 0.85 * share[1])) exit 1 }"
    -var nfill 3 -var layers 4)
set_tests_properties(example_silo PROPERTIES LABELS examples TIMEOUT 300)

# The same silo with LAMMPS GRANULAR (examples/silo/in.silo_granular, the comparison deck of
# tools/janssen.py): the same statics (3e-4 measured), the floor's share falling with the fill
# (0.98, 0.83, 0.74 measured)
add_test(NAME example_silo_granular
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/silo in.silo_granular
    "${SILO_FILLS}
     /^SILO:/ { f = 1 }
     END { if (!f || bad || k != 3 || !(share[2] < share[1]) || !(share[3] < share[2])) exit 1 }"
    -var nfill 3 -var layers 4)
set_tests_properties(example_silo_granular PROPERTIES LABELS examples TIMEOUT 300)

# The heap (examples/heap), 12 batches of 10: it comes to rest (kinetic energy below 1e-5 per
# sphere) on enduring contacts without a guard, and tools/repose.py finds its angle between 9
# and 20 degrees (measured 13.6 with hard spheres, 14.9 with GRANULAR; 5 to 8 before collisions
# took the rolling resistance; the comparison over replicas of larger heaps is bench/heap.sh's);
# the same for the GRANULAR deck
set(HEAP_CHECK "/^HEAP:/ { n = \$3 + 0; ke = \$7 + 0; g = \$9; f = 1 }
     /^REPOSE:/ { a = \$3 + 0; r = 1 }
     END { if (!f || !r || n != 120 || ke > 1e-5 * n || (g != \"\" && g != 0) || a < 9 || a > 20) exit 1 }")
add_test(NAME example_heap
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_heap.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR} in.heap "${HEAP_CHECK}" -var nfeed 12)
set_tests_properties(example_heap PROPERTIES LABELS examples TIMEOUT 300)
add_test(NAME example_heap_granular
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_heap.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR} in.heap_granular "${HEAP_CHECK}"
    -var nfeed 12)
set_tests_properties(example_heap_granular PROPERTIES LABELS examples TIMEOUT 300)

# tools/repose.py: the angle of repose of synthetic heaps of known slope, replica sets compared
add_test(NAME repose_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_repose.py ${PROJECT_SOURCE_DIR})
set_tests_properties(repose_tool PROPERTIES LABELS unit TIMEOUT 60)

# tools/packing.py: lattices of known packing fraction, exactly; replica sets compared
add_test(NAME packing_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_packing.py ${PROJECT_SOURCE_DIR})
set_tests_properties(packing_tool PROPERTIES LABELS unit TIMEOUT 60)

# tools/janssen.py: Janssen's saturation mass fitted back from fills made by the law itself,
# replica sets compared on twice their combined standard error
add_test(NAME janssen_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_janssen.py
    ${PROJECT_SOURCE_DIR})
set_tests_properties(janssen_tool PROPERTIES LABELS unit TIMEOUT 60)

# A self-gravitating cloud collapses into a rubble pile: a random packing, and the energy
# (kinetic + rotational + potential + dissipated) kept to 1 %; on one rank (direct sum) and on
# two with the tree (its locally essential tree exchange while atoms migrate)
set(RUBBLE_CHECK
  "/packing fraction/ { for (i = 1; i <= NF; i++) if (\$i == \"fraction\") phi = \$(i + 1) + 0 }
   /spin period/ { for (i = 1; i <= NF; i++) if (\$i == \"period\") p = \$(i + 1) + 0;
                   for (i = 1; i <= NF; i++) if (\$i == \"(initial\") p0 = \$(i + 1) + 0 }
   /balance error/ { err = \$NF + 0 }
   END { if (phi < 0.5 || phi > 0.7 || err > 0.01 || err < -0.01 || !(p < p0)) exit 1 }")
add_test(NAME example_rubble_pile
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/rubble_pile in.rubble_pile
    "${RUBBLE_CHECK}")
set_tests_properties(example_rubble_pile PROPERTIES LABELS examples TIMEOUT 600)
string(JOIN " " _launch ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIRUN_FLAGS})
add_test(NAME example_rubble_pile_mpi2_tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_example.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> ${PROJECT_SOURCE_DIR}/examples/rubble_pile in.rubble_pile
    "${RUBBLE_CHECK}" -var method tree)
set_tests_properties(example_rubble_pile_mpi2_tree PROPERTIES LABELS "examples;mpi" TIMEOUT 600
  ENVIRONMENT "LAUNCH=${_launch}")

# The seed study's decks (examples/seed_monolayer) on a small bed, against reference averages
# whose tolerances a change of the particles' e_n from 0.5 to 0.7 must break
add_test(NAME regression_seed_monolayer
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/seed_regression.py
    $<TARGET_FILE:LAMMPS::lmp> $<TARGET_FILE:hardsphereplugin>)
set_tests_properties(regression_seed_monolayer PROPERTIES LABELS examples TIMEOUT 600)

# The LAMMPS styles and the offline analyser give the same numbers on the same trajectory
add_test(NAME analyser_identical
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyser/check_identical.sh $<TARGET_FILE:LAMMPS::lmp>
    $<TARGET_FILE:hardsphereplugin> $<TARGET_FILE:hsanalyse> ${CMAKE_CURRENT_SOURCE_DIR}/analyser)
set_tests_properties(analyser_identical PROPERTIES LABELS examples TIMEOUT 300)
# tools/run-example.sh: --help, an unknown example, --out DIR
add_test(NAME run_example_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_run_example.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(run_example_script PROPERTIES LABELS examples TIMEOUT 600)

# The LAMMPS Python module installed by the bootstrap into the LAMMPS prefix drives the plugin
get_filename_component(LAMMPS_PYTHON_DIR "${LAMMPS_DIR}/../../python3/site-packages" ABSOLUTE)
add_test(NAME python_module
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_python_module.py
    $<TARGET_FILE:hardsphereplugin>)
set_tests_properties(python_module PROPERTIES LABELS examples TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=${LAMMPS_PYTHON_DIR}")

# study.py takes t* only at an interior maximum of alpha2
add_test(NAME study_tstar
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_study_tstar.py
    ${PROJECT_SOURCE_DIR})
set_tests_properties(study_tstar PROPERTIES LABELS unit TIMEOUT 60)

# hsanalyse rejects bad input with a message naming the argument or line
add_test(NAME analyser_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyser/check_bad_input.sh $<TARGET_FILE:hsanalyse>)
set_tests_properties(analyser_bad_input PROPERTIES LABELS unit TIMEOUT 60)
