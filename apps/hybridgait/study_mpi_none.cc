// The study's processes without MPI: one process, rank 0 (study_mpi.h).
#include "study_mpi.h"

namespace hybridgait::cli {

void StartMpi() {}
void StopMpi() {}
int MpiRank() { return 0; }
int MpiSize() { return 1; }
std::vector<Json> BroadcastRecords(const std::vector<Json>& records) { return records; }
std::vector<std::string> GatherRecords(const std::vector<std::string>&) { return {}; }

}  // namespace hybridgait::cli
