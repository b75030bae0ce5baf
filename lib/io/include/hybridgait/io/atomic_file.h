// Writing result files atomically: a reader (or a crash) never sees a half-written output.
//
// The content goes to a temporary file in the same directory as the target (so that the final
// rename(2) stays on one file system and is atomic), is flushed to disk with fsync(2), and is then
// renamed over the target. On any failure the temporary file is removed and hybridgait::Error is
// thrown, naming the path and the reason (the system's error text); the target is then untouched:
// either absent or still holding its previous content.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace hybridgait {

// Writes `content` to `path` atomically. Throws InvalidArgument if the directory of `path` does not
// exist or `path` names a directory (CheckWritablePath), hybridgait::Error on any other failure.
void WriteFileAtomically(const std::string& path, std::string_view content);

// Same, with the content produced by `write` into a stream. If `write` throws, nothing is written,
// the temporary file is removed and the exception propagates unchanged.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Checks, before any work is done, that `path` could be written: it is not empty, does not name a
// directory, and its directory exists and is a writable directory. Throws InvalidArgument
// "cannot write 'out/x.csv': directory 'out' does not exist; create it or choose another path".
// A command line calls this for every output path before it starts a long computation.
void CheckWritablePath(const std::string& path);

}  // namespace hybridgait
