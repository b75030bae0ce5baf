// hybridgait: the command-line tool (the command line itself is RunCommandLine, command_line.cc).
#include <cerrno>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>

#include "command_line.h"
#include "hybridgait/core/interrupt.h"

int main(int argc, char** argv) {
  int code = hybridgait::cli::kExitInternalError;
  // SIGINT and SIGTERM stop the work between strides; files and child processes are cleaned up.
  const hybridgait::InterruptScope interrupts(/*second_ends_process=*/true);
  try {
    code = hybridgait::cli::RunCommandLine(argc, argv);
  } catch (...) {  // never a crash, whatever escapes (e.g. from logger setup)
    std::cerr << "hybridgait: error: internal error (a bug; please report it)" << std::endl;
  }
  // A table or JSON document that did not reach stdout (disk full, closed pipe) is a failure too;
  // RunCommandLine has checked a command's own output (and undone its files), this is the rest
  // (--help).
  std::string why;
  if (!hybridgait::cli::FlushStdout(&why)) {
    std::cerr << "hybridgait: error: " << why << std::endl;
    if (code == hybridgait::cli::kExitSuccess || code == hybridgait::cli::kExitNumerical) {
      code = hybridgait::cli::kExitBadInput;
    }
  }
  return code;
}
