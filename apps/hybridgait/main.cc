// hybridgait: the command-line tool (the command line itself is RunCommandLine, command_line.cc).
#include <cerrno>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>

#include "command_line.h"

int main(int argc, char** argv) {
  int code = hybridgait::cli::kExitInternalError;
  try {
    code = hybridgait::cli::RunCommandLine(argc, argv);
  } catch (...) {  // never a crash, whatever escapes (e.g. from logger setup)
    std::cerr << "hybridgait: error: internal error (a bug; please report it)" << std::endl;
  }
  // A table or JSON document that did not reach stdout (disk full, closed pipe) is a failure too.
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    const int error = errno;
    std::cerr << "hybridgait: error: cannot write the output to stdout"
              << (error != 0 ? ": " + std::error_code(error, std::generic_category()).message()
                             : std::string())
              << "; check the disk or pipe it goes to" << std::endl;
    if (code == hybridgait::cli::kExitSuccess || code == hybridgait::cli::kExitNumerical) {
      code = hybridgait::cli::kExitBadInput;
    }
  }
  return code;
}
