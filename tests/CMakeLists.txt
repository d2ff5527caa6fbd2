add_executable(floe_tests
  test_main.cpp
  helpers.cpp
  test_scene.cpp
  test_transfer.cpp
  test_decomposition.cpp
  test_pressure.cpp
  test_density.cpp
  test_flow.cpp
  test_motion.cpp
  test_multigrid.cpp
  test_dam_break.cpp
  test_shape_matching.cpp
  test_bodies.cpp
  test_mesh.cpp
  test_heat.cpp
  test_two_phase.cpp
  test_stability.cpp
  test_checkpoint.cpp
  test_study.cpp
  test_surface.cpp
  test_contact.cpp
  test_balance.cpp
  test_probes.cpp
  test_kernels.cpp
  test_grid_kernels.cpp)
target_link_libraries(floe_tests PRIVATE floe_lib GTest::gtest)
target_compile_definitions(floe_tests PRIVATE FLOE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every test body runs on 1 rank (2 OpenMP threads) and on 2 ranks (1 thread
# each): 2 cores in all, as on the CI machine. Tests that need 2 ranks skip on 1.
set(FLOE_MPIEXEC ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
set(FLOE_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
add_test(NAME floe_1rank COMMAND ${FLOE_MPIEXEC} 1 $<TARGET_FILE:floe_tests>)
set_tests_properties(floe_1rank PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=2")
add_test(NAME floe_2ranks COMMAND ${FLOE_MPIEXEC} 2 $<TARGET_FILE:floe_tests>)
set_tests_properties(floe_2ranks PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=1")
# The same suite on the CUDA backend, where this build has it and a GPU is
# visible (skipped otherwise): 1 rank, and 2 ranks sharing the GPU(s).
if(FLOE_CUDA)
  foreach(n 1 2)
    add_test(NAME floe_cuda_${n}rank COMMAND bash -c
      "nvidia-smi -L > /dev/null 2>&1 || exit 77; exec \"$0\" \"$@\""
      ${FLOE_MPIEXEC} ${n} $<TARGET_FILE:floe_tests>)
    set_tests_properties(floe_cuda_${n}rank PROPERTIES SKIP_RETURN_CODE 77
      ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=2;FLOE_TEST_BACKEND=cuda")
  endforeach()
endif()

# The exchanges and the decomposition on 3-D rank grids: 4 ranks (2 x 2 x 1,
# 2 x 1 x 2, 1 x 2 x 2) and 8 (2 x 2 x 2), oversubscribed on small grids; and CG on
# the boxes of 4 and 8 ranks against one rank.
foreach(n 4 8)
  add_test(NAME floe_${n}ranks_decomposition COMMAND ${FLOE_MPIEXEC} ${n} $<TARGET_FILE:floe_tests>
    --gtest_filter=Halo.*:RankGrid.*:Migration.*:Balance.*:DamBreak.OneAndTwoRanksAgree*:DamBreak.CgOnRanks*)
  set_tests_properties(floe_${n}ranks_decomposition PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=1")
endforeach()

# The command line: --version says what made the build; a dry run lists the
# stages; a scene error exits 2 and names the line.
add_test(NAME cli_version COMMAND floe --version)
set_tests_properties(cli_version PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "commit: [0-9a-f]+.*backends: cpu.*mpi: .*petsc: .*hdf5: [0-9]")
add_test(NAME cli_dry_run COMMAND floe run ${PROJECT_SOURCE_DIR}/runs/default.yaml --dry-run)
set_tests_properties(cli_dry_run PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "project_pressure" FAIL_REGULAR_EXPRESSION "p2g_air|release_immiscible")
# Only a scene with air and an immiscible liquid has their stages.
add_test(NAME cli_dry_run_two_phase COMMAND floe run
  ${PROJECT_SOURCE_DIR}/runs/validation/oil_drop.yaml --set air.density=1.2 --dry-run)
set_tests_properties(cli_dry_run_two_phase PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "p2g_air.*release_immiscible")
add_test(NAME cli_scene_error COMMAND ${CMAKE_COMMAND}
  -DFLOE=$<TARGET_FILE:floe> -DSCENE=${PROJECT_SOURCE_DIR}/tests/data/typo.yaml
  -P ${PROJECT_SOURCE_DIR}/tests/expect_scene_error.cmake)
set_tests_properties(cli_scene_error PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV}")

# Faults: SIGTERM checkpoints and exits 75, SIGKILL leaves a readable checkpoint.
add_test(NAME signals_1rank COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh
  $<TARGET_FILE:floe> ${PROJECT_SOURCE_DIR}/runs/default.yaml)
add_test(NAME signals_2ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh
  $<TARGET_FILE:floe> ${PROJECT_SOURCE_DIR}/runs/default.yaml ${FLOE_MPIEXEC} 2)
set_tests_properties(signals_1rank signals_2ranks PROPERTIES
  ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=1" PASS_REGULAR_EXPRESSION "signals: ok")

# The scene parser under libFuzzer for a bounded time (when clang is present).
find_program(FLOE_CLANGXX clang++)
if(FLOE_CLANGXX)
  add_test(NAME fuzz_scene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_scene.sh
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 60)
  set_tests_properties(fuzz_scene PROPERTIES PASS_REGULAR_EXPRESSION "fuzz: ok" TIMEOUT 600)
endif()

# The batch scripts of runs/slurm against a Slurm started here (needs root and
# Debian's slurm-wlm and munge: scripts/setup.sh --tests installs them).
find_program(FLOE_SLURMCTLD slurmctld PATHS /usr/sbin)
find_program(FLOE_MUNGED munged PATHS /usr/sbin)
if(FLOE_SLURMCTLD AND FLOE_MUNGED)
  add_test(NAME slurm_jobs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh
    ${PROJECT_SOURCE_DIR} $<TARGET_FILE:floe>)
  set_tests_properties(slurm_jobs PROPERTIES PASS_REGULAR_EXPRESSION "slurm: ok" TIMEOUT 900
    SKIP_RETURN_CODE 77
    ENVIRONMENT "${FLOE_TEST_ENV}")
endif()

# cmake --install, moved, loaded as an Lmod module and run on 2 ranks (Debian's
# lmod: scripts/setup.sh --tests installs it).
add_test(NAME install_module COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
  ${PROJECT_BINARY_DIR} ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
set_tests_properties(install_module PROPERTIES PASS_REGULAR_EXPRESSION "install: ok"
  SKIP_RETURN_CODE 77 ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=1")

# The validation cases against theory at their coarsest resolutions, each held
# to its threshold (runs/validation/validate.py; the finer grids run from there).
# Needs Debian's python3 with numpy, h5py and matplotlib (setup.sh --tests).
if(EXISTS /usr/bin/python3)
  add_test(NAME validation COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/runs/validation/validate.py
    $<TARGET_FILE:floe> --coarse --work ${CMAKE_CURRENT_BINARY_DIR}/validation)
  set_tests_properties(validation PROPERTIES PASS_REGULAR_EXPRESSION "validation: ok" TIMEOUT 900
    ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=2")
endif()

# The sloshing case's estimator of a mode's frequency and decay on records whose
# answer is known (numpy only).
if(EXISTS /usr/bin/python3)
  add_test(NAME validation_fit COMMAND /usr/bin/python3
    ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_fit_oscillation.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(validation_fit PROPERTIES PASS_REGULAR_EXPRESSION "fit: ok")
endif()

# Every header the build compiled against and every library floe links comes from a
# Debian package that scripts/setup.sh (without --tests) installs or pulls in: a package
# that is here for another reason (one of --tests' packages) would hide a fresh
# machine's failure of command 1.
if(EXISTS /usr/bin/python3 AND EXISTS /usr/bin/dpkg-query)
  add_test(NAME packages COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/packages/check_packages.py
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} $<TARGET_FILE:floe> $<TARGET_FILE:floe_tests>)
  set_tests_properties(packages PROPERTIES PASS_REGULAR_EXPRESSION "packages: ok")
endif()

# Faults at the command line: a PETSc option without mpirun, a restart of a run that
# already finished, two runs on one folder (and the stale lock of a killed one), a bad
# number, --check's word that it ran.
add_test(NAME cli_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh
  $<TARGET_FILE:floe> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_faults PROPERTIES ENVIRONMENT "${FLOE_TEST_ENV};OMP_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION "faults: ok" TIMEOUT 300)

# The house's rules (docs/design.md, "Layout"): layers included only downwards,
# no C++ file over 500 lines, no MPI in kernels and stages, the launch list of
# the configure-time check whole, every kernel header reached by a test, and
# README.md's Layout section naming every folder of src/.
add_test(NAME layout COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py
  ${PROJECT_SOURCE_DIR})
