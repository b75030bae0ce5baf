#include "hybridgait/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <vector>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string SystemError(int error) { return std::strerror(error); }

// Owns the temporary file until it has been renamed: the destructor removes it on every early exit
// (error or exception), so no partial file is ever left behind.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& target) : target_(target) {
    // mkstemp in the target's directory: rename() within one directory is atomic.
    std::string pattern = target + ".tmp.XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0) {
      const int error = errno;
      throw Error("cannot write '" + target + "': cannot create a temporary file in '" +
                  DirectoryOf(target) + "': " + SystemError(error));
    }
    name_.assign(name.data());
    // mkstemp makes the file 0600; results are ordinary files, so apply the usual umask instead.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd_, static_cast<mode_t>(0666) & ~mask);
  }
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!name_.empty()) ::unlink(name_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  void Write(std::string_view content) {
    const char* data = content.data();
    size_t left = content.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        Fail("write failed");
      }
      data += n;
      left -= static_cast<size_t>(n);
    }
  }

  void Commit() {
    if (::fsync(fd_) != 0) Fail("fsync failed");
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail("close failed");
    if (::rename(name_.c_str(), target_.c_str()) != 0) Fail("rename failed");
    name_.clear();  // renamed: nothing to remove any more
    // Make the rename itself durable. A failure here leaves a complete file, so it is not an error.
    const int dir = ::open(DirectoryOf(target_).c_str(), O_RDONLY | O_DIRECTORY);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }

 private:
  [[noreturn]] void Fail(const char* what) {
    const int error = errno;
    throw Error("cannot write '" + target_ + "': " + what + ": " + SystemError(error));
  }

  std::string target_;
  std::string name_;
  int fd_ = -1;
};

}  // namespace

void CheckWritablePath(const std::string& path) {
  Require(!path.empty(), "output path is empty; give a file name such as out.csv");
  Require(path.back() != '/', "cannot write '" + path +
                                  "': it names a directory; give a file name such as " + path +
                                  "out.csv");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw InvalidArgument("cannot write '" + path + "': it is a directory; give a file name");
  }
  const std::string dir = DirectoryOf(path);
  if (::stat(dir.c_str(), &st) != 0) {
    throw InvalidArgument("cannot write '" + path + "': directory '" + dir +
                          "' does not exist; create it or choose another path");
  }
  if (!S_ISDIR(st.st_mode)) {
    throw InvalidArgument("cannot write '" + path + "': '" + dir +
                          "' is not a directory; choose another path");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InvalidArgument("cannot write '" + path + "': directory '" + dir +
                          "' is not writable; choose another path");
  }
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  CheckWritablePath(path);
  TemporaryFile file(path);
  file.Write(content);
  file.Commit();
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
