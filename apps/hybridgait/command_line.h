// The whole command line as one function, so that the hybridgait binary (main.cc) and in-process
// tests (the command-line fuzz in tests/cli) run exactly the same code.
#pragma once

#include "common.h"

namespace hybridgait::cli {

// Parses argv, runs the selected subcommand under `control` (check_only: every input is checked,
// nothing is computed or written) and returns the exit status; bad input prints its one line on
// stderr. Throws only if logging cannot be set up.
// The files a command writes are written all or nothing, also when its stdout cannot be written
// (exit 2, every file it wrote undone: OutputTransaction, hybridgait/text/atomic_file.h).
int RunCommandLine(int argc, char** argv, const RunControl& control = {});

// Flushes stdout (std::cout and C's stdout): false with *why ("cannot write the output to stdout:
// No space left on device; ...") if what was written did not all get there. Once it has said
// false, it says true: the failure is reported once.
bool FlushStdout(std::string* why);

}  // namespace hybridgait::cli
