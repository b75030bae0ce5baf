// Running the hybridgait binary from tests: a shell command with stdout captured, stderr sent to a
// file, and the exit status; plus the small text helpers such tests need.
#pragma once

#include <string>
#include <vector>

namespace hybridgait::testing {

struct CommandOutput {
  int exit_code = -1;  // -1: did not exit normally (a crash or a signal)
  std::string out;     // everything written to stdout
  std::string err;     // everything written to stderr
};

// A fresh folder /tmp/<prefix>.XXXXXX for one test, removed with everything in it (permissions
// restored first) when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// 'text' quoted for /bin/sh (single quotes; embedded quotes escaped).
std::string ShellQuote(const std::string& text);

// Runs `command` with /bin/sh, stdout captured, stderr redirected to `stderr_path` (read back into
// the result, then removed).
CommandOutput RunCommand(const std::string& command, const std::string& stderr_path);

// The contents of a file ("" if it cannot be read).
std::string ReadFileText(const std::string& path);

// `text` split at newlines (no trailing empty line).
std::vector<std::string> SplitLines(const std::string& text);

}  // namespace hybridgait::testing
