# EBNN_WITH_MPI: `mpirun -np N ebnn run ...` spreads the units of a run over
# N processes (docs/cluster.md). On by default when an MPI (Debian:
# libopenmpi-dev) is found; without it, ebnn runs on the threads of one
# process and refuses to run under an MPI launcher.
#
# Only the C API is used: the deprecated C++ bindings stay out
# (MPI_CXX_SKIP_MPICXX), and MPI::MPI_CXX is the C library with the C++
# compiler's flags.
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI COMPONENTS CXX QUIET)
option(EBNN_WITH_MPI "Spread the units of `ebnn run` over MPI ranks (needs an MPI library)" ${MPI_CXX_FOUND})
if(EBNN_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "EBNN_WITH_MPI is ON but no MPI was found (Debian: apt-get install libopenmpi-dev), "
                      "or configure with -DEBNN_WITH_MPI=OFF")
endif()
message(STATUS "ebnn: EBNN_WITH_MPI=${EBNN_WITH_MPI}")

# ebnn_use_mpi(<target> <source>...): the listed sources of <target> are
# compiled only with EBNN_WITH_MPI, which also links MPI and defines
# EBNN_WITH_MPI to 1 (else 0) for the target's sources. Call it in the
# folder that made the target.
function(ebnn_use_mpi target)
  if(EBNN_WITH_MPI)
    target_link_libraries(${target} PRIVATE MPI::MPI_CXX)
    target_compile_definitions(${target} PRIVATE EBNN_WITH_MPI=1)
  else()
    target_compile_definitions(${target} PRIVATE EBNN_WITH_MPI=0)
    set_source_files_properties(${ARGN} PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endfunction()

# EBNN_MPIEXEC: the command line that starts N ranks on this machine, with
# N to follow (tests, benchmarks), and EBNN_MPIEXEC_ENVIRONMENT its
# variables: Open MPI refuses more ranks than cores unless oversubscribed,
# refuses root unless told twice (CI runs as root), and in containers
# cannot use cross-memory attach for its shared-memory transport.
if(EBNN_WITH_MPI)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _ebnn_mpiexec_version ERROR_QUIET)
  set(EBNN_MPIEXEC ${MPIEXEC_EXECUTABLE} ${MPIEXEC_PREFLAGS} ${MPIEXEC_NUMPROC_FLAG})
  set(EBNN_MPIEXEC_ENVIRONMENT "")
  if(_ebnn_mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(EBNN_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_PREFLAGS} ${MPIEXEC_NUMPROC_FLAG})
    set(EBNN_MPIEXEC_ENVIRONMENT OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
        OMPI_MCA_btl_vader_single_copy_mechanism=none)
  endif()
endif()
