// The study's processes under MPI (`mpirun -np N hybridgait study FILE`): grid points are split
// over the ranks, rank 0 gathers the results and writes every file. Built with Open MPI's headers
// when CMake finds them (study_mpi.cc, which opens libmpi at run time, only under mpirun); without
// them (study_mpi_none.cc), and in a process not started by mpirun, there is one process of
// rank 0 and these calls do nothing.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/text/json.h"

namespace hybridgait::cli {

// Starts MPI if this process was started by mpirun (and the build has MPI); idempotent.
void StartMpi();
// Ends MPI (at exit of main); nothing if it was not started.
void StopMpi();
int MpiRank();  // 0 without MPI
int MpiSize();  // 1 without MPI
// Rank 0's records on every rank.
std::vector<Json> BroadcastRecords(const std::vector<Json>& records);
// On rank 0: every other rank's lines, rank by rank; elsewhere: empty. Collective.
std::vector<std::string> GatherRecords(const std::vector<std::string>& lines);
// Point to point: `message` to rank `to`, and the next message from rank `from` (a sweep's
// column start, from worker threads one at a time: MPI is started with MPI_THREAD_SERIALIZED).
// Without MPI there is no other rank to send to: Error.
void SendText(int to, const std::string& message);
std::string ReceiveText(int from);

}  // namespace hybridgait::cli
