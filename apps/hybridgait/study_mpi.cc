// The study's processes under Open MPI (study_mpi.h): started only when mpirun started this
// process (OMPI_COMM_WORLD_SIZE is set), so that a plain `hybridgait study` never touches MPI.
// The C API only: without these, mpi.h declares the MPI-2 C++ bindings and the executable links
// libmpi_cxx, one more shared library for the loader at every start (BENCHMARKS.md).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>
#include <string>

#include "hybridgait/core/errors.h"
#include "study_mpi.h"

namespace hybridgait::cli {
namespace {

bool started = false;
int rank = 0, size = 1;

// MPI_Finalize when the process ends normally (a static's destructor, after main returns).
struct Finalizer {
  ~Finalizer() { StopMpi(); }
};

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed; check the mpirun setup");
}

std::string Gathered(const std::string& mine, std::vector<int>* counts) {
  int n = static_cast<int>(mine.size());
  counts->assign(static_cast<size_t>(size), 0);
  Check(MPI_Gather(&n, 1, MPI_INT, counts->data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> offsets(static_cast<size_t>(size), 0);
  long total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[static_cast<size_t>(r)] = static_cast<int>(total);
    total += (*counts)[static_cast<size_t>(r)];
  }
  std::string all(rank == 0 ? static_cast<size_t>(total) : 0, '\0');
  Check(MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), counts->data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  return all;
}

}  // namespace

void StartMpi() {
  if (started || std::getenv("OMPI_COMM_WORLD_SIZE") == nullptr) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    // Serialized: the sweep's column start is sent and received from worker threads, never two
    // MPI calls at a time.
    int provided = MPI_THREAD_SINGLE;
    Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_SERIALIZED) {
      throw Error("MPI: this MPI library does not allow calls from worker threads "
                  "(MPI_THREAD_SERIALIZED); use Open MPI 4 or later");
    }
  }
  started = true;
  static Finalizer finalizer;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}

void StopMpi() {
  if (!started) return;
  started = false;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

int MpiRank() { return rank; }
int MpiSize() { return size; }

std::vector<Json> BroadcastRecords(const std::vector<Json>& records) {
  if (size == 1) return records;
  std::string text;
  if (rank == 0) text = Json(records).dump();
  int n = static_cast<int>(text.size());
  Check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  text.resize(static_cast<size_t>(n));
  Check(MPI_Bcast(text.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::vector<Json> out;
  for (const Json& j : Json::parse(text)) out.push_back(j);
  return out;
}

std::vector<std::string> GatherRecords(const std::vector<std::string>& lines) {
  if (size == 1) return {};
  std::string mine;
  for (const std::string& l : lines) mine += l + "\n";
  std::vector<int> counts;
  const std::string all = Gathered(mine, &counts);
  std::vector<std::string> out;
  if (rank != 0) return out;
  for (size_t pos = 0, next; (next = all.find('\n', pos)) != std::string::npos; pos = next + 1) {
    out.push_back(all.substr(pos, next - pos));
  }
  return out;
}

namespace {
constexpr int kTextTag = 17;  // point-to-point messages of the grid jobs
}  // namespace

void SendText(int to, const std::string& message) {
  if (!started || to < 0 || to >= size || to == rank) throw Error("SendText: no such other rank");
  Check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, to, kTextTag,
                 MPI_COMM_WORLD),
        "MPI_Send");
}

std::string ReceiveText(int from) {
  if (!started || from < 0 || from >= size || from == rank) throw Error("ReceiveText: no such other rank");
  MPI_Status status;
  Check(MPI_Probe(from, kTextTag, MPI_COMM_WORLD, &status), "MPI_Probe");
  int n = 0;
  Check(MPI_Get_count(&status, MPI_CHAR, &n), "MPI_Get_count");
  std::string text(static_cast<size_t>(n), '\0');
  Check(MPI_Recv(text.data(), n, MPI_CHAR, from, kTextTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

}  // namespace hybridgait::cli
