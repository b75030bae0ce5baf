// The whole command line as one function, so that the hybridgait binary (main.cc) and in-process
// tests (the command-line fuzz in tests/cli) run exactly the same code.
#pragma once

#include "common.h"

namespace hybridgait::cli {

// Parses argv, runs the selected subcommand under `control` (check_only: every input is checked,
// nothing is computed or written) and returns the exit status; bad input prints its one line on
// stderr. Throws only if logging cannot be set up.
int RunCommandLine(int argc, char** argv, const RunControl& control = {});

}  // namespace hybridgait::cli
