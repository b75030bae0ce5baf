// The study's processes under MPI (study_mpi.h). The executable does not link MPI: libmpi (and
// the eight libraries it loads) is opened with dlopen only when mpirun started this process, so
// that every other start of `hybridgait` loads none of it (BENCHMARKS.md, start-up). mpi.h gives
// the types and signatures; the functions and Open MPI's predefined handles (MPI_COMM_WORLD,
// MPI_INT, MPI_CHAR are addresses of globals in libmpi) are looked up in the opened library.
// The C API only: without these, mpi.h declares the MPI-2 C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <dlfcn.h>
#include <mpi.h>

#include <cstdlib>
#include <string>

#include "hybridgait/core/errors.h"
#include "study_mpi.h"

#if !defined(HYBRIDGAIT_MPI_LIBRARY) || !defined(HYBRIDGAIT_MPI_SONAME)
#error "apps/hybridgait/CMakeLists.txt sets HYBRIDGAIT_MPI_LIBRARY and HYBRIDGAIT_MPI_SONAME"
#endif

namespace hybridgait::cli {
namespace {

// The MPI functions this file calls, each as a pointer of the type mpi.h declares.
#define HYBRIDGAIT_MPI_FUNCTIONS(X)                                                            \
  X(MPI_Initialized) X(MPI_Init_thread) X(MPI_Finalized) X(MPI_Finalize) X(MPI_Comm_rank)      \
  X(MPI_Comm_size) X(MPI_Gather) X(MPI_Gatherv) X(MPI_Bcast) X(MPI_Send) X(MPI_Probe)          \
  X(MPI_Get_count) X(MPI_Recv)

struct MpiLibrary {
#define HYBRIDGAIT_MPI_POINTER(name) decltype(&::name) name = nullptr;
  HYBRIDGAIT_MPI_FUNCTIONS(HYBRIDGAIT_MPI_POINTER)
#undef HYBRIDGAIT_MPI_POINTER
  MPI_Comm comm_world{};
  MPI_Datatype type_int{}, type_char{};
};

MpiLibrary mpi;  // filled by Open, at the first StartMpi under mpirun
bool started = false;
int rank = 0, size = 1;

// True when a launcher started this process as one rank of a job: Open MPI's mpirun sets
// OMPI_COMM_WORLD_SIZE, PMIx launchers (prterun, srun --mpi=pmix) PMIX_RANK.
bool UnderMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

void* Symbol(void* library, const char* name) {
  void* address = dlsym(library, name);
  if (address == nullptr) {
    throw Error(std::string("MPI: ") + HYBRIDGAIT_MPI_LIBRARY + " has no " + name +
                "; install the Open MPI this hybridgait was built with, or run without mpirun");
  }
  return address;
}

// Opens libmpi once, with its symbols global (Open MPI's components, opened by libmpi itself,
// resolve against them), by the path found at configure time and then by its soname.
void Open() {
  if (mpi.MPI_Init_thread != nullptr) return;
  void* library = dlopen(HYBRIDGAIT_MPI_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) library = dlopen(HYBRIDGAIT_MPI_SONAME, RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) {
    const char* why = dlerror();
    throw Error(std::string("MPI: cannot load ") + HYBRIDGAIT_MPI_SONAME + " (" +
                (why != nullptr ? why : "not found") +
                "); install the Open MPI this hybridgait was built with, or run without mpirun");
  }
  MpiLibrary opened;
#define HYBRIDGAIT_MPI_LOOKUP(name) \
  opened.name = reinterpret_cast<decltype(&::name)>(Symbol(library, #name));
  HYBRIDGAIT_MPI_FUNCTIONS(HYBRIDGAIT_MPI_LOOKUP)
#undef HYBRIDGAIT_MPI_LOOKUP
#if defined(OPEN_MPI)
  opened.comm_world = static_cast<MPI_Comm>(Symbol(library, "ompi_mpi_comm_world"));
  opened.type_int = static_cast<MPI_Datatype>(Symbol(library, "ompi_mpi_int"));
  opened.type_char = static_cast<MPI_Datatype>(Symbol(library, "ompi_mpi_char"));
#else  // MPICH and its derivatives: the handles are integer constants
  opened.comm_world = MPI_COMM_WORLD;
  opened.type_int = MPI_INT;
  opened.type_char = MPI_CHAR;
#endif
  mpi = opened;
}
#undef HYBRIDGAIT_MPI_FUNCTIONS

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
  Check(mpi.MPI_Gather(&n, 1, mpi.type_int, counts->data(), 1, mpi.type_int, 0, mpi.comm_world),
        "MPI_Gather");
  std::vector<int> offsets(static_cast<size_t>(size), 0);
  long total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[static_cast<size_t>(r)] = static_cast<int>(total);
    total += (*counts)[static_cast<size_t>(r)];
  }
  std::string all(rank == 0 ? static_cast<size_t>(total) : 0, '\0');
  Check(mpi.MPI_Gatherv(mine.data(), n, mpi.type_char, all.data(), counts->data(), offsets.data(),
                        mpi.type_char, 0, mpi.comm_world),
        "MPI_Gatherv");
  return all;
}

}  // namespace

void StartMpi() {
  if (started || !UnderMpirun()) return;
  Open();
  int initialized = 0;
  mpi.MPI_Initialized(&initialized);
  if (!initialized) {
    // Serialized: the sweep's column start is sent and received from worker threads, never two
    // MPI calls at a time.
    int provided = MPI_THREAD_SINGLE;
    Check(mpi.MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided),
          "MPI_Init_thread");
    if (provided < MPI_THREAD_SERIALIZED) {
      throw Error("MPI: this MPI library does not allow calls from worker threads "
                  "(MPI_THREAD_SERIALIZED); use Open MPI 4 or later");
    }
  }
  started = true;
  static Finalizer finalizer;
  mpi.MPI_Comm_rank(mpi.comm_world, &rank);
  mpi.MPI_Comm_size(mpi.comm_world, &size);
}

void StopMpi() {
  if (!started) return;
  started = false;
  int finalized = 0;
  mpi.MPI_Finalized(&finalized);
  if (!finalized) mpi.MPI_Finalize();
}

int MpiRank() { return rank; }
int MpiSize() { return size; }

std::vector<Json> BroadcastRecords(const std::vector<Json>& records) {
  if (size == 1) return records;
  std::string text;
  if (rank == 0) text = Json(records).dump();
  int n = static_cast<int>(text.size());
  Check(mpi.MPI_Bcast(&n, 1, mpi.type_int, 0, mpi.comm_world), "MPI_Bcast");
  text.resize(static_cast<size_t>(n));
  Check(mpi.MPI_Bcast(text.data(), n, mpi.type_char, 0, mpi.comm_world), "MPI_Bcast");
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
  Check(mpi.MPI_Send(message.data(), static_cast<int>(message.size()), mpi.type_char, to, kTextTag,
                     mpi.comm_world),
        "MPI_Send");
}

std::string ReceiveText(int from) {
  if (!started || from < 0 || from >= size || from == rank) throw Error("ReceiveText: no such other rank");
  MPI_Status status;
  Check(mpi.MPI_Probe(from, kTextTag, mpi.comm_world, &status), "MPI_Probe");
  int n = 0;
  Check(mpi.MPI_Get_count(&status, mpi.type_char, &n), "MPI_Get_count");
  std::string text(static_cast<size_t>(n), '\0');
  Check(mpi.MPI_Recv(text.data(), n, mpi.type_char, from, kTextTag, mpi.comm_world,
                     MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

}  // namespace hybridgait::cli
