#include "hybridgait/text/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"

namespace hybridgait {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSymlinkDepth = 16;

std::string ErrorText(int error) { return std::error_code(error, std::generic_category()).message(); }

// How a resolved output path is written.
enum class TargetKind {
  kFile,        // a new or existing regular file: temporary file + rename
  kDevice,      // a character device or a FIFO: opened and written in place
  kDescriptor,  // an already open descriptor (/dev/stdout, /dev/fd/N)
};

struct Target {
  std::string path;     // as the user gave it, for messages
  std::string written;  // the file actually written (symbolic links followed)
  TargetKind kind = TargetKind::kFile;
  bool exists = false;  // kFile: the file exists (its mode is kept)
  fs::perms perms = fs::perms::none;
  int fd = -1;  // kDescriptor
  bool fifo = false;
};

std::string DirectoryOf(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return dir.empty() ? std::string(".") : dir;
}

[[noreturn]] void Refuse(const std::string& path, const std::string& why) {
  throw InvalidArgument("cannot write '" + path + "': " + why);
}

// /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: the descriptor number, else -1.
int DescriptorOf(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0) {
      const std::string digits = path.substr(prefix.size());
      if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) {
        return -1;
      }
      return std::stoi(digits);
    }
  }
  return -1;
}

void CheckDirectory(const std::string& path, const std::string& file) {
  const std::string dir = DirectoryOf(file);
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    Refuse(path, "directory '" + dir + "' does not exist; create it or choose another path");
  }
  if (!fs::is_directory(st)) Refuse(path, "'" + dir + "' is not a directory; choose another path");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    Refuse(path, "directory '" + dir + "' is not writable; choose another path");
  }
}

Target Resolve(const std::string& path, const std::string& file, int depth) {
  Target t;
  t.path = path;
  t.written = file;
  if (const int fd = DescriptorOf(file); fd >= 0) {
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags < 0) Refuse(path, "descriptor " + std::to_string(fd) + " is not open; choose a file");
    if ((flags & O_ACCMODE) == O_RDONLY) {
      Refuse(path, "descriptor " + std::to_string(fd) + " is open for reading only; choose a file");
    }
    t.kind = TargetKind::kDescriptor;
    t.fd = fd;
    return t;
  }
  if (file.back() == '/') {
    Refuse(path, "it names a directory; give a file name such as " + file + "out.csv");
  }
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(file, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    Refuse(path, ec.message() + "; choose another path");
  }
  if (fs::is_symlink(link)) {
    if (depth >= kMaxSymlinkDepth) Refuse(path, "too many levels of symbolic links");
    fs::path to = fs::read_symlink(file, ec);
    if (ec) Refuse(path, "cannot read the symbolic link: " + ec.message());
    if (to.is_relative()) to = fs::path(DirectoryOf(file)) / to;
    return Resolve(path, to.string(), depth + 1);
  }
  switch (link.type()) {
    case fs::file_type::not_found:
      CheckDirectory(path, file);
      return t;
    case fs::file_type::regular:
      if ((link.permissions() & (fs::perms::owner_write | fs::perms::group_write |
                                 fs::perms::others_write)) == fs::perms::none ||
          ::access(file.c_str(), W_OK) != 0) {
        Refuse(path, "it is a read-only file; make it writable (chmod u+w) or choose another path");
      }
      CheckDirectory(path, file);
      t.exists = true;
      t.perms = link.permissions();
      return t;
    case fs::file_type::directory:
      Refuse(path, "it is a directory; give a file name");
    case fs::file_type::character:
    case fs::file_type::fifo:
      if (::access(file.c_str(), W_OK) != 0) Refuse(path, "it is not writable; choose another path");
      t.kind = TargetKind::kDevice;
      t.fifo = link.type() == fs::file_type::fifo;
      return t;
    case fs::file_type::block:
      Refuse(path, "it is a block device; write results to a regular file");
    case fs::file_type::socket:
      Refuse(path, "it is a socket; write results to a regular file");
    default:
      Refuse(path, "it is not a regular file; choose another path");
  }
}

Target Resolve(const std::string& path) {
  if (path.empty()) throw InvalidArgument("output path is empty; give a file name such as out.csv");
  return Resolve(path, path, 0);
}

[[noreturn]] void Fail(const Target& t, const char* what, int error) {
  throw Error("cannot write '" + t.path + "': " + what + ": " + ErrorText(error));
}

void WriteAll(const Target& t, int fd, std::string_view content) {
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(t, "write failed", errno);
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
}

// Writes to a device, FIFO or open descriptor, in place.
void WriteInPlace(const Target& t, std::string_view content) {
  if (t.kind == TargetKind::kDescriptor) {
    WriteAll(t, t.fd, content);
    return;
  }
  // A FIFO is opened without blocking, so that one nobody reads is an error rather than a hang.
  const int fd = ::open(t.written.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | (t.fifo ? O_NONBLOCK : 0));
  if (fd < 0) {
    if (t.fifo && errno == ENXIO) {
      throw Error("cannot write '" + t.path + "': no process reads from the FIFO; start the "
                  "reader first or choose a regular file");
    }
    Fail(t, "open failed", errno);
  }
  if (t.fifo) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  try {
    WriteAll(t, fd, content);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) Fail(t, "close failed", errno);
}

// The journal of the living OutputTransaction (null: none): per file written, in order, its
// previous content's hidden name (empty: it did not exist, or could not be kept).
struct JournalEntry {
  std::string written, kept;
  bool existed = false;
  bool directory = false;  // a directory the command made (NoteNewDirectory)
};
std::mutex g_journal_mutex;
std::unique_ptr<std::vector<JournalEntry>> g_journal;

// Before `target` is renamed over: notes it in the journal, keeping its content if it exists.
void Journal(const Target& target, const std::string& hidden_name) {
  std::lock_guard<std::mutex> lock(g_journal_mutex);
  if (g_journal == nullptr) return;
  for (const JournalEntry& e : *g_journal) {
    if (e.written == target.written) return;  // its state before the command is noted already
  }
  JournalEntry e{target.written, "", target.exists};
  if (target.exists && ::link(target.written.c_str(), hidden_name.c_str()) == 0) e.kept = hidden_name;
  // A file whose content cannot be kept (no hard links here) is left as written by a rollback.
  if (!target.exists || !e.kept.empty()) g_journal->push_back(std::move(e));
}

// Owns the temporary file until it has been renamed: the destructor removes it on every early exit
// (error or exception), so no partial file is ever left behind.
class TemporaryFile {
 public:
  explicit TemporaryFile(const Target& target) : target_(target) {
    // A short hidden name in the target's directory (rename(2) within a directory is atomic), made
    // with O_EXCL and mode 0666: the kernel applies the umask, as for any file the user creates.
    static std::atomic<unsigned> counter{0};
    const std::string dir = DirectoryOf(target.written);
    for (int attempt = 0; fd_ < 0; ++attempt) {
      name_ = (fs::path(dir) / (".hybridgait-" + std::to_string(::getpid()) + "-" +
                                std::to_string(counter++) + ".tmp"))
                  .string();
      fd_ = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ < 0 && (errno != EEXIST || attempt > 100)) {
        const int error = errno;
        name_.clear();
        throw Error("cannot write '" + target.path + "': cannot create a temporary file in '" +
                    dir + "': " + ErrorText(error));
      }
    }
    if (target.exists) {
      std::error_code ec;  // keep the replaced file's permissions; failing that, the umask's
      fs::permissions(name_, target.perms, ec);
    }
  }
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!name_.empty()) ::unlink(name_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  // The whole content, flushed to disk and closed.
  void Fill(std::string_view content) {
    WriteAll(target_, fd_, content);
    if (::fsync(fd_) != 0) Fail(target_, "fsync failed", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail(target_, "close failed", errno);
  }

  void Commit() {
    Journal(target_, name_ + ".old");
    std::error_code ec;
    fs::rename(name_, target_.written, ec);
    if (ec) Fail(target_, "rename failed", ec.value());
    name_.clear();  // renamed: nothing to remove any more
    // Make the rename itself durable. A failure here leaves a complete file, so it is not an error.
    const int dir = ::open(DirectoryOf(target_.written).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }

 private:
  Target target_;
  std::string name_;
  int fd_ = -1;
};

// The file a target names, for telling two outputs apart.
std::string Identity(const Target& t) {
  if (t.kind == TargetKind::kDescriptor) return "fd:" + std::to_string(t.fd);
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(t.written, ec), ec);
  return ec ? t.written : p.lexically_normal().string();
}

std::vector<Target> ResolveDistinct(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<Target> targets;
  std::vector<std::string> owners;
  for (const auto& [option, path] : outputs) {
    if (path.empty() && !option.empty()) continue;
    Target t = Resolve(path);
    for (size_t k = 0; k < targets.size(); ++k) {
      const bool device = t.kind != TargetKind::kFile;  // e.g. --out /dev/null --plot /dev/null
      if (!device && Identity(targets[k]) == Identity(t)) {
        throw InvalidArgument(
            (owners[k].empty() ? std::string("two outputs") : owners[k] + " and " + option) +
            " both name '" + path + "'; give each output its own file");
      }
    }
    targets.push_back(std::move(t));
    owners.push_back(option);
  }
  return targets;
}

// The core of every write: all targets checked, all temporaries complete, devices written, then
// every rename.
void WriteAllOrNothing(const std::vector<std::pair<std::string, std::string_view>>& files) {
  std::vector<std::pair<std::string, std::string>> named;
  for (const auto& f : files) named.emplace_back("", f.first);
  const std::vector<Target> targets = ResolveDistinct(named);
  std::vector<std::unique_ptr<TemporaryFile>> temporaries(files.size());
  for (size_t k = 0; k < files.size(); ++k) {
    if (targets[k].kind == TargetKind::kFile) {
      temporaries[k] = std::make_unique<TemporaryFile>(targets[k]);
      temporaries[k]->Fill(files[k].second);
    }
  }
  // After an interrupt (core/interrupt.h) nothing is written: the temporaries go with the throw.
  ThrowIfInterrupted("the output files were written");
  for (size_t k = 0; k < files.size(); ++k) {
    if (targets[k].kind != TargetKind::kFile) WriteInPlace(targets[k], files[k].second);
  }
  for (auto& t : temporaries) {
    if (t) t->Commit();
  }
}

}  // namespace

OutputTransaction::OutputTransaction() {
  std::lock_guard<std::mutex> lock(g_journal_mutex);
  Require(g_journal == nullptr, "OutputTransaction: one is open already");
  g_journal = std::make_unique<std::vector<JournalEntry>>();
}

OutputTransaction::~OutputTransaction() { Commit(); }

void OutputTransaction::Commit() {
  std::lock_guard<std::mutex> lock(g_journal_mutex);
  if (g_journal == nullptr) return;
  for (const JournalEntry& e : *g_journal) {
    if (!e.kept.empty()) ::unlink(e.kept.c_str());
  }
  g_journal.reset();
}

void OutputTransaction::Rollback() {
  std::lock_guard<std::mutex> lock(g_journal_mutex);
  if (g_journal == nullptr) return;
  for (auto e = g_journal->rbegin(); e != g_journal->rend(); ++e) {
    if (e->directory) {
      ::rmdir(e->written.c_str());  // only if empty
    } else if (!e->kept.empty()) {
      ::rename(e->kept.c_str(), e->written.c_str());
    } else if (!e->existed) {
      ::unlink(e->written.c_str());
    }
  }
  g_journal.reset();
}

void OutputTransaction::NoteNewDirectory(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_journal_mutex);
  if (g_journal != nullptr) g_journal->push_back({path, "", false, true});
}

void CheckWritablePath(const std::string& path) { Resolve(path); }

void CheckOutputPaths(const std::vector<std::pair<std::string, std::string>>& outputs) {
  ResolveDistinct(outputs);
}

void WriteFilesAtomically(const std::vector<OutputFile>& files) {
  std::vector<std::pair<std::string, std::string_view>> views;
  for (const OutputFile& f : files) views.emplace_back(f.path, f.content);
  WriteAllOrNothing(views);
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  WriteAllOrNothing({{path, content}});
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  CheckWritablePath(path);
  // Render first, so that a throwing writer never touches the file system.
  std::ostringstream stream;
  write(stream);
  if (!stream) throw Error("cannot write '" + path + "': formatting the content failed");
  WriteFileAtomically(path, stream.str());
}

}  // namespace hybridgait
