// Writing result files: atomically where the path is (or will be) a regular file, so that a reader
// (or a crash) never sees a half-written output; straight to the device where it is not.
//
// What an output path may name, and what happens to it:
//   - nothing yet, or a regular file: the content goes to a temporary file in the same directory
//     (so that the final rename(2) stays on one file system and is atomic), is flushed with
//     fsync(2) and renamed over the target. A replaced file keeps its permission bits; a new one
//     gets 0666 less the process umask, as any file the user creates.
//   - a read-only regular file (no write permission for this user, or no write bit at all, even
//     for root): refused, InvalidArgument; it is never replaced behind the user's back.
//   - a symbolic link: followed (up to 16 levels); the rules apply to what it points to, and the
//     link itself stays a link (a dangling link makes its target file).
//   - /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: written to that open descriptor.
//   - a character device (/dev/null, a terminal): written straight to it, not atomically.
//   - a FIFO: written straight to it; a FIFO that no process reads is an error, not a hang.
//   - a directory, a block device, a socket: refused, InvalidArgument.
// On any failure nothing of the new content is visible under the target's name, every temporary
// file is removed and hybridgait::Error (InvalidArgument for a path that cannot be an output) is
// thrown, naming the path and the reason.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hybridgait {

// Writes `content` to `path` (atomically where `path` is a regular file; see above). Throws
// InvalidArgument if `path` cannot be an output (CheckWritablePath), hybridgait::Error on any
// other failure.
void WriteFileAtomically(const std::string& path, std::string_view content);

// Same, with the content produced by `write` into a stream. If `write` throws, nothing is written,
// and the exception propagates unchanged.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Several outputs of one command, all or nothing: every path is checked, every regular-file target
// gets its complete temporary file, devices and FIFOs are written, and only then is every
// temporary renamed over its target. A failure before the renames leaves every target untouched.
struct OutputFile {
  std::string path;
  std::string content;
};
void WriteFilesAtomically(const std::vector<OutputFile>& files);

// The regular files one command writes, undoable until the command has finished (all or nothing
// also when its stdout cannot be written). While an OutputTransaction lives, a file that a write
// replaces keeps its previous content under a hidden name in its directory (a hard link, made
// once per file); Rollback() puts every replaced file back and removes every new one, Commit()
// drops the kept contents (the destructor commits). Devices and FIFOs are written straight and
// are not undone. At most one lives at a time. A process killed outright (SIGKILL) leaves the kept
// contents as hidden files (.hybridgait-*.tmp.old), as it may leave a temporary file.
class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  void Commit();
  void Rollback();
  // A directory the command made for its files (a study's DIR): a rollback removes it too, once
  // its files are gone, if it is empty. Nothing without a living transaction.
  static void NoteNewDirectory(const std::string& path);
};

// Checks, before any work is done, that `path` could be written by WriteFileAtomically: it is not
// empty, names no directory, block device or socket, is not a read-only file, and the directory
// of a regular target exists and is writable. Throws InvalidArgument
// "cannot write 'out/x.csv': directory 'out' does not exist; create it or choose another path".
// A command line calls this for every output path before it starts a long computation.
void CheckWritablePath(const std::string& path);

// CheckWritablePath for every (option, path) pair with a non-empty path, and that no two of them
// name the same file ("--out and --plot both name 'x'; give each output its own file").
void CheckOutputPaths(const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace hybridgait
