// The study's processes without MPI: one process, rank 0 (study_mpi.h).
#include "hybridgait/core/errors.h"
#include "study_mpi.h"

namespace hybridgait::cli {

void StartMpi() {}
void StopMpi() {}
int MpiRank() { return 0; }
int MpiSize() { return 1; }
std::vector<Json> BroadcastRecords(const std::vector<Json>& records) { return records; }
std::vector<std::string> GatherRecords(const std::vector<std::string>&) { return {}; }
// Never called: with one process, RunGridJob is given no send and receive.
void SendText(int, const std::string&) { throw Error("SendText: built without MPI"); }
std::string ReceiveText(int) { throw Error("ReceiveText: built without MPI"); }

}  // namespace hybridgait::cli
