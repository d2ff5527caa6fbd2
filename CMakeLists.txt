cmake_minimum_required(VERSION 3.25)
project(floe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# --- CUDA backend: on when nvcc is found --------------------------------------
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
  set(_floe_cuda_default ON)
else()
  set(_floe_cuda_default OFF)
endif()
option(FLOE_CUDA "Build the CUDA backend" ${_floe_cuda_default})
if(FLOE_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90) # Hopper (H100, H200)
  endif()
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)
  find_package(CUDAToolkit REQUIRED)
endif()

# --- sanitizers: tests/sanitize.sh ---------------------------------------------
# AddressSanitizer and UndefinedBehaviorSanitizer on the host code, every finding
# fatal. The CUDA kernels have compute-sanitizer instead.
option(FLOE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (CPU backend)" OFF)
if(FLOE_SANITIZE)
  if(FLOE_CUDA)
    message(FATAL_ERROR "FLOE_SANITIZE builds the CPU backend only: add -DFLOE_CUDA=OFF")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (Debian packages, see README.md) ----------------------------
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "floe needs a parallel HDF5 (Debian: libhdf5-openmpi-dev)")
endif()
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
# Surfaces from particles (floe mesh): OpenVDB (its Find module wants Boost's
# iostreams development files, which floe does not use, so the library directly).
find_library(FLOE_OPENVDB openvdb REQUIRED)
find_package(TBB REQUIRED)
find_package(Imath REQUIRED)
find_package(PNG REQUIRED)

# --- the library --------------------------------------------------------------
# Sources that launch kernels through parallel_for: compiled by nvcc when the
# CUDA backend is on (the kernels are written once, see src/backend/exec.hpp).
set(FLOE_KERNEL_SOURCES
  src/backend/memory.cpp
  src/backend/exec.cpp
  src/model/particles.cpp
  src/state/make_grid.cpp
  src/setup/seed.cpp
  src/setup/seed_lattice.cpp
  src/stages/sort_particles.cpp
  src/backend/scan.cpp
  src/backend/replay.cpp
  src/stages/predict_pressure.cpp
  src/stages/p2g.cpp
  src/stages/apply_forces.cpp
  src/stages/build_level_set.cpp
  src/stages/project_pressure.cpp
  src/stages/project_density.cpp
  src/stages/sealed_regions.cpp
  src/solvers/multigrid.cpp
  src/solvers/multigrid_levels.cpp
  src/solvers/multigrid_cycle.cpp
  src/stages/extrapolate_velocity.cpp
  src/stages/g2p_advect.cpp
  src/state/measure.cpp
  src/stages/body_sums.cpp
  src/stages/diffuse_heat.cpp
  src/stages/melt.cpp
  src/stages/shape_match.cpp
  src/stages/contact/virtual_boundary.cpp
  src/stages/contact/passes.cpp
  src/stages/contact/walls.cpp
  src/stages/contact/bodies.cpp
  src/stages/contact/prevent_penetration.cpp
  src/stages/release_immiscible.cpp
  src/stages/emit.cpp
  src/stages/move_obstacles.cpp
  src/stages/drain.cpp
  src/decomposition/balance.cpp
  src/io/probes.cpp
  src/decomposition/halo.cpp
  src/decomposition/migrate.cpp)
set(FLOE_HOST_SOURCES
  src/model/scene.cpp
  src/setup/scene_file.cpp
  src/setup/scene_matter.cpp
  src/setup/scene_flow.cpp
  src/setup/scene_settings.cpp
  src/driver/invariants.cpp
  src/io/hdf5_io.cpp
  src/io/checkpoint.cpp
  src/tools/metrics.cpp
  src/tools/study.cpp
  src/tools/surface.cpp
  src/io/render.cpp
  src/model/mesh.cpp
  src/model/mesh_crossings.cpp
  src/model/mesh_distance.cpp
  src/solvers/cell_solver.cpp
  src/solvers/petsc_pressure.cpp
  src/kernels/scatter.cpp
  src/driver/pipeline.cpp
  src/stages/migrate.cpp
  src/state/simulation.cpp
  src/setup/make_simulation.cpp
  src/setup/rebalance.cpp
  src/model/bodies.cpp
  src/io/output.cpp
  src/io/output_lock.cpp
  src/driver/run.cpp
  src/driver/observers.cpp
  src/driver/preflight.cpp
  src/driver/args.cpp
  src/io/provenance.cpp
  src/decomposition/decomposition.cpp)

# A kernel launched from a host-only source compiles and then throws on the GPU
# at run time ("cuda launch from a host-only file"): stop here instead. Every
# macro and function of src/backend/ that launches one (tests/layout checks
# that the list is whole).
set(FLOE_LAUNCHES "parallel_for\\(|stepped_for\\(|sum_by_key<|detail::reduce\\(|reduce_sum\\(|reduce_max\\(|reduce_sums<|FLOE_SUMS\\(|FLOE_LAMBDA|FLOE_KERNEL\\(|FLOE_FOR\\(|FLOE_SUM\\(|FLOE_MAX\\(")
foreach(_src ${FLOE_HOST_SOURCES} src/main.cpp)
  file(READ ${_src} _text)
  string(REGEX MATCH "${FLOE_LAUNCHES}" _launch "${_text}")
  if(_launch)
    message(FATAL_ERROR "${_src} launches kernels (${_launch}) but is in FLOE_HOST_SOURCES: "
      "move it to FLOE_KERNEL_SOURCES so that nvcc compiles it in a CUDA build")
  endif()
endforeach()

add_library(floe_lib STATIC ${FLOE_KERNEL_SOURCES} ${FLOE_HOST_SOURCES})
set_target_properties(floe_lib PROPERTIES OUTPUT_NAME floe)
target_include_directories(floe_lib PUBLIC src)
target_include_directories(floe_lib PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(floe_lib PUBLIC ${HDF5_C_DEFINITIONS})
# Where floe study finds scripts/plot_study.py (FLOE_SOURCE_DIR overrides it).
target_compile_definitions(floe_lib PRIVATE FLOE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
target_link_libraries(floe_lib PUBLIC MPI::MPI_CXX MPI::MPI_C OpenMP::OpenMP_CXX
  PkgConfig::PETSC ${HDF5_C_LIBRARIES} Eigen3::Eigen yaml-cpp ${FLOE_OPENVDB} TBB::tbb Imath::Imath PNG::PNG)
target_compile_options(floe_lib PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wno-unused-parameter>)
if(FLOE_CUDA)
  set_source_files_properties(${FLOE_KERNEL_SOURCES} PROPERTIES LANGUAGE CUDA)
  target_compile_definitions(floe_lib PUBLIC FLOE_HAVE_CUDA=1)
  target_compile_options(floe_lib PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr -Xcompiler=-fopenmp>)
  target_link_libraries(floe_lib PUBLIC CUDA::cudart)
endif()

# --- host instruction set -------------------------------------------------------
# The CPU kernels are built for x86-64-v3 (AVX2 and FMA: Intel since 2013, AMD
# since 2017): on the 64^3 dam break (2 cores) 67 -> 63 ms/step against plain
# x86-64, g2p and p2g gaining most (runs/bench/NOTES.md). Set FLOE_HOST_ARCH to
# native for the build machine alone, or empty for the compiler's default
# (older CPUs). Public: the tests and their reference loops compile the same.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_floe_arch_default x86-64-v3)
else()
  set(_floe_arch_default "")
endif()
set(FLOE_HOST_ARCH "${_floe_arch_default}" CACHE STRING "-march of the host code (empty: the compiler's default)")
if(FLOE_HOST_ARCH)
  target_compile_options(floe_lib PUBLIC
    $<$<COMPILE_LANGUAGE:CXX>:-march=${FLOE_HOST_ARCH}>
    $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-march=${FLOE_HOST_ARCH}>)
endif()

# --- provenance: the commit at every build, the rest at configure ---------------
add_custom_target(floe_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/floe_git_version.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/floe_git_version.hpp
  COMMENT "floe: the commit this build is made from")
add_dependencies(floe_lib floe_git_version)
target_include_directories(floe_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(FLOE_CUDA)
  set(_floe_cuda_arch "${CMAKE_CUDA_ARCHITECTURES}")
else()
  set(_floe_cuda_arch "")
endif()
set_source_files_properties(src/io/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "FLOE_VERSION=\"${PROJECT_VERSION}\";FLOE_HOST_ARCH=\"${FLOE_HOST_ARCH}\";FLOE_CUDA_ARCHITECTURES=\"${_floe_cuda_arch}\"")

add_executable(floe src/main.cpp)
target_link_libraries(floe PRIVATE floe_lib)

# --- tests ----------------------------------------------------------------------
enable_testing()
add_subdirectory(tests)

# --- install: cmake --install build --prefix P ------------------------------------
# P/bin/floe, the scenes, studies and Slurm scripts under P/share/floe, and an Lmod
# module (P/share/modulefiles/floe/<version>.lua) that finds P from where it lies.
# The libraries floe links stay where they are (Debian's, CUDA's): their
# directories go into the executable's run path, so the install runs anywhere.
include(GNUInstallDirs)
set_target_properties(floe PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS floe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY runs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/floe/runs
  PATTERN "bench/results" EXCLUDE PATTERN "out" EXCLUDE)
install(FILES scripts/plot_study.py scripts/contact_sheet.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/floe/scripts)
# The MPI by name: its launcher's first line ("mpiexec (OpenRTE) 4.1.4").
execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _floe_mpi_text
  ERROR_QUIET RESULT_VARIABLE _floe_mpi_rc)
string(REGEX REPLACE "[\n\r\"].*" "" FLOE_MPI_NAME "${_floe_mpi_text}")
string(STRIP "${FLOE_MPI_NAME}" FLOE_MPI_NAME)
if(NOT FLOE_MPI_NAME OR NOT _floe_mpi_rc EQUAL 0)
  set(FLOE_MPI_NAME "MPI ${MPI_CXX_VERSION}")
endif()
set(FLOE_MPIEXEC "${MPIEXEC_EXECUTABLE}")
set(FLOE_VERSION "${PROJECT_VERSION}")
if(FLOE_CUDA)
  set(FLOE_BACKENDS "cpu, cuda (sm_${CMAKE_CUDA_ARCHITECTURES})")
else()
  set(FLOE_BACKENDS "cpu")
endif()
configure_file(cmake/floe.lua.in ${CMAKE_CURRENT_BINARY_DIR}/floe.lua @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/floe.lua
  DESTINATION ${CMAKE_INSTALL_DATADIR}/modulefiles/floe RENAME ${PROJECT_VERSION}.lua)
