# MPI ranks as the workers of a run (ebnn/experiment/mpi_scheduler.hpp,
# docs/cluster.md), under `mpiexec -n 2`: the scheduler, the domain-theory
# cache shared between ranks, and `ebnn run` giving the files of a
# one-process run. Only in a build with EBNN_WITH_MPI.
if(NOT EBNN_WITH_MPI)
  # Started by mpirun (as its variable says), a build without MPI refuses
  # to run the experiment once per process.
  add_test(NAME "mpi: a build without MPI refuses a run that mpirun started"
    COMMAND ebnn run "${PROJECT_SOURCE_DIR}/examples/configs/quick.json" --out mpirun-refused -q)
  set_tests_properties("mpi: a build without MPI refuses a run that mpirun started" PROPERTIES
    ENVIRONMENT "OMPI_COMM_WORLD_SIZE=2;EBNN_PLUGIN_PATH="
    PASS_REGULAR_EXPRESSION "ebnn: error: this ebnn was built without MPI .*OMPI_COMM_WORLD_SIZE=2")
  return()
endif()

add_executable(test_mpi scheduler_test.cpp domain_theory_sharing_test.cpp)
target_link_libraries(test_mpi PRIVATE ebnn_test_main ebnn::experiment Catch2::Catch2 MPI::MPI_CXX)
target_compile_definitions(test_mpi PRIVATE
  EBNN_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test-plugins" EBNN_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_mpi ebnn_test_plugins ebnn)
# run_on_ranks.sh runs these plugins (through `ebnn`).
foreach(plugin mlp nearest simworld)
  if(TARGET ebnn-${plugin})
    add_dependencies(test_mpi ebnn-${plugin})
  endif()
endforeach()

# One CTest test per Catch2 test case, each on 2 ranks. Open MPI keeps some
# allocations to the end of the process: lsan.supp (ASan builds).
foreach(name
    "every unit runs once, and every rank, rank 0 included, runs units at the same time"
    "the units handed out are rank 0's list, several workers per rank share them"
    "a unit that fails ends the run on every rank: its rank reports the error, the others its exit code"
    "ranks that ask for one domain theory at once train it once and share it"
    "a published domain theory is read while a writer holds its folder's lock"
    "an MPI launcher is recognised by the variables it sets")
  # Catch2 reads ',' in a test spec as "or": escaped, the spec is the whole name.
  string(REPLACE "," "\\," spec "${name}")
  add_test(NAME "test_mpi: ${name}" COMMAND ${EBNN_MPIEXEC} 2 $<TARGET_FILE:test_mpi> --warn NoTests "${spec}")
  set_tests_properties("test_mpi: ${name}" PROPERTIES TIMEOUT 300
    ENVIRONMENT "${EBNN_MPIEXEC_ENVIRONMENT};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

add_test(NAME "test_mpi: ebnn run on 2 ranks writes the files of one process, resumes, fails as one"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_on_ranks.sh" $<TARGET_FILE:ebnn> "${CMAKE_BINARY_DIR}/test-plugins"
          ${EBNN_MPIEXEC})
set_tests_properties("test_mpi: ebnn run on 2 ranks writes the files of one process, resumes, fails as one"
  PROPERTIES TIMEOUT 300 ENVIRONMENT
  "${EBNN_MPIEXEC_ENVIRONMENT};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;EBNN_PLUGIN_PATH=")
