// The hybridgait command line as a function: sets up logging, registers the subcommands listed in
// CMakeLists.txt (generated subcommands.inc), parses, runs, and maps every error to an exit code
// in one place (README, "Command line").
#include <glog/logging.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <regex>
#include <string>
#include <system_error>

#include "builtin_models.h"
#include "command_line.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/core/log.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/text/atomic_file.h"

#define HYBRIDGAIT_SUBCOMMAND(name)                                     \
  namespace hybridgait::cli::cmd_##name {                               \
    void Register(CLI::App& parent, ::hybridgait::cli::CommandList& c); \
  }
#include "subcommands.inc"
#undef HYBRIDGAIT_SUBCOMMAND

namespace hybridgait::cli {
namespace {

// Bad input is reported on exactly one line of stderr: the problem and the fix.
void PrintErrorLine(const std::string& context, const std::string& what) {
  std::string line = what;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << context << ": error: " << line << std::endl;
}

// CLI11's wording of a wrong number of values ("--out: At Most 1 required but received 2",
// "--vary: 1 required NAMES missing") in hybridgait's: the option, what is wrong, the fix.
std::string Reworded(const CLI::ParseError& e) {
  const std::string what = e.what();
  std::smatch m;
  if (std::regex_match(what, m, std::regex("(-[^:]*): At Most ([0-9]+) required but received ([0-9]+)"))) {
    return m[1].str() + " takes " + (m[2] == "1" ? std::string("one value") : m[2].str() + " values") +
           ", got " + m[3].str() + "; give it " + (m[2] == "1" ? "once" : "at most " + m[2].str() + " values");
  }
  if (std::regex_match(what, m, std::regex("(-[^:]*): ([0-9]+) required (.*) missing"))) {
    return m[1].str() + " needs a value; give e.g. " + m[1].str() + " " + m[3].str();
  }
  return what;
}

// "hybridgait simulate" if a subcommand was selected, else "hybridgait".
std::string Context(const CLI::App& app) {
  const auto selected = app.get_subcommands();
  return selected.empty() ? std::string("hybridgait") : "hybridgait " + selected[0]->get_name();
}

void SetUpLogging() {
  // Logs go to stderr; the library's logger is the one named "hybridgait" (core/log.h).
  auto logger = spdlog::get("hybridgait");
  if (!logger) logger = spdlog::stderr_color_mt("hybridgait");
  logger->set_pattern("[%n] [%l] %v");
  logger->set_level(spdlog::level::warn);
  // Ceres logs through glog: its warnings and trust-region errors are not hybridgait's, every
  // outcome is reported in the result's status and message. Only a fatal glog error (a bug in a
  // dependency) still reaches stderr, and glog writes no log files.
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("hybridgait");
}

}  // namespace

int RunCommandLine(int argc, char** argv, const RunControl& control) {
  SetUpLogging();
  CLI::App app{"hybridgait: periodic gaits of legged systems modeled as hybrid dynamical systems"};
  app.name("hybridgait");
  app.require_subcommand(1);
  app.set_version_flag("--version", "hybridgait " HYBRIDGAIT_VERSION, "Print the version and exit");
  app.fallthrough();  // -v may come after the subcommand
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Debug logging on stderr");
  app.footer(
      "Exit status: 0 success; 2 bad input (one line on stderr names the problem and the fix); 3 a "
      "numerical outcome that is not a success (reason in the output).\n");

  CommandList commands;
#define HYBRIDGAIT_SUBCOMMAND(name) cmd_##name::Register(app, commands);
#include "subcommands.inc"
#undef HYBRIDGAIT_SUBCOMMAND
  // --plugin on every subcommand: models from plugins, loaded (after HYBRIDGAIT_PLUGIN_PATH's)
  // into the process's registry before the subcommand runs.
  std::vector<std::string> plugins;
  for (CLI::App* sub : app.get_subcommands({})) {
    sub->add_option("--plugin", plugins,
                    "Load the models of a plugin FILE.so (repeatable; also the colon-separated "
                    "list HYBRIDGAIT_PLUGIN_PATH)")
        ->allow_extra_args(false)
        ->type_name("FILE");
  }

  // "--out=" with nothing after the '=': CLI11 would take the next word as the value (so
  // "--out= --json" wrote a file named "--json"); refuse it as the empty value it is.
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;  // what follows is positional
    if (word.size() > 3 && word.compare(0, 2, "--") == 0 && word.back() == '=' &&
        word.find('=') == word.size() - 1) {
      const std::string sub = argc > 1 && argv[1][0] != '-' ? std::string(" ") + argv[1] : "";
      PrintErrorLine("hybridgait" + sub,
                     "empty value for " + word.substr(0, word.size() - 1) +
                         "; give a value or leave the option out to use its default");
      return kExitBadInput;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all
    return app.exit(e, std::cout, std::cerr);
  } catch (const InvalidArgument& e) {
    // A numerical option outside its schema range, refused while the line was parsed
    // (AddNumberOption).
    PrintErrorLine(Context(app), e.what());
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    const std::string context = Context(app);
    if (app.get_subcommands().empty()) {
      // "hybridgait simulat ...": say which word is wrong rather than "a subcommand is required".
      for (int i = 1; i < argc; ++i) {
        const std::string word = argv[i];
        if (word == "-v" || word == "--verbose") continue;
        if (!word.empty() && word[0] == '-') {
          PrintErrorLine(context, "unknown option '" + word +
                                      "' before the subcommand; give a subcommand first and its "
                                      "options after it; run 'hybridgait --help' for usage");
          return kExitBadInput;
        }
        std::vector<std::string> known;
        for (const CLI::App* sub : app.get_subcommands({})) known.push_back(sub->get_name());
        PrintErrorLine(context, "unknown subcommand '" + word + "'; known: " + JoinNames(known) +
                                    "; run 'hybridgait --help' for usage");
        return kExitBadInput;
      }
    }
    PrintErrorLine(context, Reworded(e) + "; run '" + context + " --help' for usage");
    return kExitBadInput;
  }
  if (verbose) Logger().set_level(spdlog::level::debug);

  const std::string context = Context(app);
  // All or nothing: the files of a command that fails part-way, is interrupted or cannot write its
  // stdout are undone (replaced files back, new ones removed).
  OutputTransaction outputs;
  const auto failed = [&](int code, const std::string& line) {
    outputs.Rollback();
    PrintErrorLine(context, line);
    return code;
  };
  try {
    RejectEmptyValues(app);
    LoadPluginPath(&Models());
    for (const std::string& plugin : plugins) LoadPlugin(plugin, &Models(), "--plugin");
    const int code = commands.RunSelected(control);
    // Interrupted between strides (core/interrupt.h) with nothing left to write: the run is cut
    // short all the same, and says so.
    ThrowIfInterrupted("the command finished");
    std::string why;
    if (!FlushStdout(&why)) return failed(kExitBadInput, why);
    outputs.Commit();
    return code;
  } catch (const Interrupted& e) {  // exit 128 + the signal, as a shell reports a killed command
    return failed(128 + InterruptSignal(), e.what());
  } catch (const InvalidArgument& e) {  // UnknownName included
    return failed(kExitBadInput, e.what());
  } catch (const Error& e) {  // e.g. an output file that cannot be written
    return failed(kExitBadInput, e.what());
  } catch (const CLI::Error& e) {
    return failed(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return failed(kExitInternalError, "out of memory; use fewer strides or a larger --output-interval");
  } catch (const std::exception& e) {
    return failed(kExitInternalError, std::string("internal error (a bug; please report it): ") + e.what());
  }
}

bool FlushStdout(std::string* why) {
  static bool reported = false;  // a failure is reported once (RunCommandLine, then main)
  if (reported) return true;
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout) return true;
  reported = true;
  const int error = errno;
  *why = "cannot write the output to stdout" +
         (error != 0 ? ": " + std::error_code(error, std::generic_category()).message()
                     : std::string()) +
         "; check the disk or pipe it goes to";
  return false;
}

}  // namespace hybridgait::cli
