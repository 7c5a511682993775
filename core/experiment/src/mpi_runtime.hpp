#pragma once
// MPI for this process: started once, by the first scheduler that needs it,
// and finished when the process exits. Only the thread that started it
// calls MPI (MPI_THREAD_FUNNELED suffices; the worker threads never do).
#include <mpi.h>

#include <string>

namespace ebnn::experiment::mpi {

/// MPI_Init_thread on the first call; MPI_Finalize at exit. Throws Error
/// if MPI cannot start or offers less than MPI_THREAD_FUNNELED.
void start();

/// start() has run and MPI is not finalised.
bool running();

int rank();
int size();

/// Throws Error naming `what` if `code` is not MPI_SUCCESS.
void check(int code, const char* what);

/// Waits for `request` without keeping a core busy (OpenMPI's blocking
/// calls poll): MPI_Test, then a short sleep, until it completes.
void wait(MPI_Request& request);

/// `text` to `destination` with `tag`; returns when the buffer is free.
void send(const std::string& text, int destination, int tag);

/// A message with `tag` from `source` (MPI_ANY_SOURCE: any) if one has
/// arrived; `from` gets its sender. Never blocks.
bool try_receive(int source, int tag, std::string& text, int& from);

}  // namespace ebnn::experiment::mpi
