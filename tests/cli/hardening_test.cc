// Defect classes of the command line, each tested over every option it concerns (read from the
// subcommands' own --help, so that a new option is covered as soon as it exists):
//   - an empty value is an error naming the option, never the default;
//   - numeric options refuse NaN, infinities, overflow and absurd values before any work;
//   - output paths: every kind of existing path (device, FIFO, symbolic link, directory, read-only
//     file, missing directory, /dev/stdout) for every output option;
//   - several outputs of one command are written all or nothing;
//   - a failed write to stdout is a failure;
//   - bounds on work and output (rows of --out, events per stride);
//   - stderr holds only hybridgait's own lines (no Ceres / glog output).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "run_command.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using Json = nlohmann::json;
using hybridgait::testing::ShellQuote;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
  std::vector<std::string> err_lines;
};

class Hardening : public ::testing::Test {
 protected:

  // Runs hybridgait with `args`, then `shell_suffix` appended to the command as it is (e.g. a
  // redirection), in dir_.
  Result Run(const std::vector<std::string>& args, const std::string& shell_suffix = "",
             const std::string& shell_prefix = "") const {
    std::string command = shell_prefix + "cd " + ShellQuote(dir_) + " && " +
                          ShellQuote(HYBRIDGAIT_CLI_PATH);
    for (const std::string& a : args) command += " " + ShellQuote(a);
    command += shell_suffix;
    const auto r = hybridgait::testing::RunCommand(command, dir_ + ".stderr");
    return {r.exit_code, r.out, r.err, hybridgait::testing::SplitLines(r.err)};
  }

  // Exit 2 with exactly one error line on stderr matching `regex`.
  void ExpectBadInput(const std::vector<std::string>& args, const std::string& regex) const {
    const Result r = Run(args);
    std::string command;
    for (const std::string& a : args) command += " " + ShellQuote(a);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out << r.err;
    ASSERT_EQ(r.err_lines.size(), 1u) << command << "\n" << r.err;
    EXPECT_THAT(r.err_lines[0], ::testing::ContainsRegex("^hybridgait( [a-z-]+)?: error: "));
    EXPECT_THAT(r.err_lines[0], ::testing::ContainsRegex(regex)) << command;
    EXPECT_TRUE(r.out.empty()) << command << "\n" << r.out;
  }

  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  const hybridgait::testing::ScratchDir scratch_{"hybridgait_hardening"};
  const std::string dir_ = scratch_.path();
};

std::string ReadText(const std::string& path) { return hybridgait::testing::ReadFileText(path); }

// The options of a subcommand that take a value, with the type name its --help shows.
std::map<std::string, std::string> ValueOptions(const std::string& subcommand) {
  // (RunCommand removes its stderr file afterwards: never give it a path that is not its own.)
  const auto r = hybridgait::testing::RunCommand(
      ShellQuote(HYBRIDGAIT_CLI_PATH) + " " + subcommand + " --help",
      "/tmp/hybridgait_hardening_help." + std::to_string(::getpid()) + ".stderr");
  std::map<std::string, std::string> options;
  const std::regex line("^  (--[a-z-]+) ([A-Z][A-Z.=a-z]*)");
  for (const std::string& l : hybridgait::testing::SplitLines(r.out)) {
    std::smatch m;
    if (std::regex_search(l, m, line)) options[m[1]] = m[2];
  }
  return options;
}

// A valid command line of each subcommand that does little work.
const std::map<std::string, std::vector<std::string>>& BaseCommands() {
  static const std::map<std::string, std::vector<std::string>> base{
      {"models", {"models"}},
      {"check-model", {"check-model", "simplest_walker"}},
      {"simulate", {"simulate", "simplest_walker"}},
      {"find-cycle", {"find-cycle", "simplest_walker", "--floquet", "none"}},
      {"continue", {"continue", "simplest_walker", "--param", "slope", "--to", "0.0095",
                    "--max-points", "3"}},
      {"bifurcations", {"bifurcations", "simplest_walker", "--param", "slope", "--to", "0.0095",
                        "--max-points", "3"}},
      {"study", {"study", "s.toml"}},
      {"optimize", {"optimize", "simplest_walker", "--objective", "speed", "--vary", "slope",
                    "--max-evals", "2", "--floquet", "none"}},
  };
  return base;
}

// A valid value of every option that takes one (the test fails for an option missing here).
const std::map<std::string, std::string>& ValidValues() {
  static const std::map<std::string, std::string> values{
      {"--set", "slope=0.009"}, {"--init", "theta=0.2"}, {"--strides", "1"},
      {"--max-events", "10"},   {"--out", "o.csv"},      {"--output-interval", "0.1"},
      {"--rtol", "1e-9"},       {"--atol", "1e-11"},     {"--t-max", "10"},
      {"--method", "bdf"},      {"--free", "theta"},     {"--periodic", "theta"},
      {"--floquet", "fd"},      {"--max-iterations", "20"}, {"--residual-tolerance", "1e-9"},
      {"--param", "slope"},     {"--to", "0.0095"},      {"--from", "0.009"},
      {"--step", "0.01"},       {"--max-step", "0.02"},  {"--max-points", "3"},
      {"--plot", "p.svg"},      {"--plot-y", "speed"},   {"--save", "b.json"},
      {"--resume", "b.json"},    {"--objective", "speed"}, {"--vary", "slope"},
      {"--bounds", "slope=0.005:0.012"}, {"--algorithm", "cobyla"}, {"--max-evals", "2"},
      {"--threads", "1"},       {"--plugin", "plugin.so"},
      {"--starts", "1"},        {"--seed", "1"},
      {"--max-period", "2"},   {"--max-depth", "1"},      {"--switch-at", "0.0151"},
      {"--shooting", "multiple"}, {"--segments", "1"},  {"--max-multiplier", "1.5"},
      {"--min-event-rate", "0.01"}, {"--initial-step", "0.05"},
  };
  return values;
}

// `args` without `option` and its value.
std::vector<std::string> WithoutOption(const std::vector<std::string>& args,
                                       const std::string& option) {
  std::vector<std::string> out;
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] == option) {
      ++k;  // and its value
    } else {
      out.push_back(args[k]);
    }
  }
  return out;
}

// `args` with `option` given once, as `value`.
std::vector<std::string> WithOption(const std::vector<std::string>& args, const std::string& option,
                                    const std::string& value) {
  std::vector<std::string> out = WithoutOption(args, option);
  out.push_back(option);
  out.push_back(value);
  return out;
}

TEST_F(Hardening, EveryOptionWithAnEmptyValueIsAnErrorNamingIt) {
  int checked = 0;
  for (const auto& [sub, base] : BaseCommands()) {
    for (const auto& [option, type] : ValueOptions(sub)) {
      SCOPED_TRACE(sub + " " + option);
      // (--output-interval needs --out.)
      const std::vector<std::string> start =
          option == "--output-interval" ? WithOption(base, "--out", "o.csv") : base;
      std::vector<std::string> args = WithOption(start, option, "");
      std::vector<std::string> equals = WithoutOption(start, option);
      equals.push_back(option + "=");
      ExpectBadInput(args, "empty value for " + option + "; give a value or leave the option out");
      ExpectBadInput(equals, "(empty value for " + option + "|" + option + ": 1 required)");
      // "--opt=" before other words must not take the next word as its value (it did: "--out=
      // --json" wrote a file named "--json").
      std::vector<std::string> early{base[0], option + "="};
      early.insert(early.end(), start.begin() + 1, start.end());
      ExpectBadInput(WithoutOption(early, option), "empty value for " + option + "; give a value");
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);  // every subcommand's options were found in its --help
  ExpectBadInput({"simulate", ""}, "empty value for MODEL");
  ExpectBadInput({"study", ""}, "empty value for FILE");
}

TEST_F(Hardening, EveryOptionHasAValidValueInThisTest) {
  for (const auto& [sub, base] : BaseCommands()) {
    for (const auto& [option, type] : ValueOptions(sub)) {
      EXPECT_TRUE(ValidValues().count(option) || (sub == "study" && option == "--out"))
          << sub << " " << option << " (" << type << "): add it to ValidValues()";
    }
  }
}

TEST_F(Hardening, EveryNumericOptionRefusesNonNumbersAndOverflow) {
  int checked = 0;
  for (const auto& [sub, base] : BaseCommands()) {
    for (const auto& [option, type] : ValueOptions(sub)) {
      if (type != "X" && type != "N" && type != "H" && type != "DT" && type != "VALUE") continue;
      SCOPED_TRACE(sub + " " + option);
      for (const char* bad : {"nan", "inf", "-inf", "1e999", "0.5x", "0x10", " 1", "1,5"}) {
        std::vector<std::string> args = WithOption(base, option, bad);
        if (option == "--output-interval") args.insert(args.end(), {"--out", "o.csv"});
        ExpectBadInput(args, "for " + option);
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 17);
  EXPECT_TRUE(Entries().empty());
}

TEST_F(Hardening, AbsurdValuesAreRefusedWithTheLimit) {
  for (const std::string sub : {"simulate", "find-cycle", "continue"}) {
    const std::vector<std::string> base = BaseCommands().at(sub);
    const auto with = [&](const std::vector<std::string>& extra) {
      return WithOption(base, extra[0], extra[1]);
    };
    SCOPED_TRACE(sub);
    ExpectBadInput(with({"--rtol", "0.5"}), "'0.5' for --rtol: must lie in \\[1e-14, 0.001\\]");
    ExpectBadInput(with({"--rtol", "1e-30"}), "'1e-30' for --rtol: must lie in");
    ExpectBadInput(with({"--atol", "1"}), "'1' for --atol: must lie in \\[1e-20, 0.001\\]");
    ExpectBadInput(with({"--atol", "0"}), "'0' for --atol");
    ExpectBadInput(with({"--t-max", "1e100"}), "'1e100' for --t-max: .*at most 1e\\+06");
    ExpectBadInput(with({"--t-max", "1e300"}), "for --t-max: .*at most");
    ExpectBadInput(with({"--t-max", "-1"}), "for --t-max");
  }
  ExpectBadInput(WithOption(BaseCommands().at("find-cycle"), "--residual-tolerance", "1"),
                 "'1' for --residual-tolerance: must be positive and at most 0.0001");
  // The largest allowed t_max works: the walker still takes its stride.
  const Result r = Run({"simulate", "simplest_walker", "--t-max", "1e6", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["status"], "completed");
  const Result c = Run({"find-cycle", "passive_biped", "--t-max", "1e6", "--floquet", "none",
                        "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(Json::parse(c.out)["status"], "converged");
}

TEST_F(Hardening, OutputRowsAreBoundedBeforeTheSimulationStarts) {
  ExpectBadInput({"simulate", "simplest_walker", "--out", "o.csv", "--output-interval", "1e-300"},
                 "--out would need up to 1e\\+301 rows .*limit of 1e\\+06; give a larger "
                 "--output-interval");
  ExpectBadInput({"simulate", "simplest_walker", "--out", "o.csv", "--output-interval", "1e-9"},
                 "limit of 1e\\+06");
  ExpectBadInput({"simulate", "simplest_walker", "--out", "o.csv", "--strides", "1000000"},
                 "--strides 1000000 x --t-max 10 / --output-interval 0.01");
  EXPECT_TRUE(Entries().empty());
  // At the limit it runs.
  const Result r = Run({"simulate", "simplest_walker", "--out", "o.csv", "--output-interval",
                        "1e-5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(Json::parse(r.out)["out"]["rows"].get<long>(), 300000);
}

TEST_F(Hardening, MaxEventsCountsTheLastStride) {
  const Result r = Run({"simulate", "simplest_walker", "--strides", "5", "--max-events", "5",
                        "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["strides"], 5);
  EXPECT_EQ(j["events"].size(), 5u);
  const Result s = Run({"simulate", "simplest_walker", "--strides", "5", "--max-events", "4",
                        "--json"});
  ASSERT_EQ(s.exit_code, 3) << s.err;
  const Json k = Json::parse(s.out);
  EXPECT_EQ(k["status"], "max_events");
  EXPECT_EQ(k["strides"], 4);  // four logged stride-ending events, four strides
  EXPECT_EQ(k["events"].size(), 4u);
  // Without --max-events the budget grows with the strides: 20000 strides need 20000 events,
  // more than the library's default of 10000.
  const Result many = Run({"simulate", "rimless_wheel", "--strides", "20000", "--method",
                           "dopri5", "--json"});
  ASSERT_EQ(many.exit_code, 0) << many.err;
  EXPECT_EQ(Json::parse(many.out)["strides"], 20000);
}

// The output options of every subcommand, each a command line with {} where the path goes.
std::vector<std::pair<std::string, std::vector<std::string>>> OutputOptions() {
  return {
      {"simulate --out", {"simulate", "simplest_walker", "--out", "{}"}},
      {"continue --out", {"continue", "simplest_walker", "--param", "slope", "--to", "0.0095",
                          "--max-points", "3", "--out", "{}"}},
      {"continue --plot", {"continue", "simplest_walker", "--param", "slope", "--to", "0.0095",
                           "--max-points", "3", "--plot", "{}"}},
      {"continue --save", {"continue", "simplest_walker", "--param", "slope", "--to", "0.0095",
                           "--max-points", "3", "--save", "{}"}},
      {"bifurcations --out", {"bifurcations", "simplest_walker", "--param", "slope", "--to",
                              "0.0095", "--max-points", "3", "--out", "{}"}},
      {"bifurcations --plot", {"bifurcations", "simplest_walker", "--param", "slope", "--to",
                               "0.0095", "--max-points", "3", "--plot", "{}"}},
      {"bifurcations --save", {"bifurcations", "simplest_walker", "--param", "slope", "--to",
                               "0.0095", "--max-points", "3", "--save", "{}"}},
  };
}

std::vector<std::string> With(std::vector<std::string> args, const std::string& path) {
  for (std::string& a : args) {
    if (a == "{}") a = path;
  }
  return args;
}

TEST_F(Hardening, EveryOutputOptionCoversEveryKindOfPath) {
  // The test's list is complete: every FILE.* option of every subcommand is in it.
  for (const auto& [sub, base] : BaseCommands()) {
    for (const auto& [option, type] : ValueOptions(sub)) {
      if (type.rfind("FILE.", 0) != 0 || option == "--resume") continue;
      bool listed = false;
      for (const auto& [name, args] : OutputOptions()) listed |= name == sub + " " + option;
      EXPECT_TRUE(listed) << sub << " " << option << ": add it to OutputOptions()";
    }
  }
  for (const auto& [name, args] : OutputOptions()) {
    SCOPED_TRACE(name);
    // A character device is written straight to and stays a device.
    Result r = Run(With(args, "/dev/null"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    // /dev/stdout: the content arrives on stdout.
    r = Run(With(args, "/dev/stdout"), " > out.txt");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(ReadText(Path("out.txt")).size(), 100u);
    fs::remove(Path("out.txt"));
    // A FIFO nobody reads is an error, not a hang; one that is read gets the content.
    ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0644), 0);
    ExpectBadInput(With(args, "fifo"), "cannot write 'fifo': no process reads from the FIFO");
    EXPECT_TRUE(fs::is_fifo(Path("fifo")));
    r = Run(With(args, "fifo"), " >/dev/null", "(cat " + ShellQuote(Path("fifo")) + " > " +
                                                   ShellQuote(Path("read.txt")) + " &); sleep 0.2; ");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_fifo(Path("fifo")));
    for (int wait = 0; wait < 50 && ReadText(Path("read.txt")).size() < 100; ++wait) ::usleep(20000);
    EXPECT_GT(ReadText(Path("read.txt")).size(), 100u);
    fs::remove(Path("fifo"));
    fs::remove(Path("read.txt"));
    // A symbolic link stays a link; the file it points to gets the content (also when dangling).
    fs::create_symlink("target.txt", Path("link"));
    r = Run(With(args, "link"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(Path("link")));
    EXPECT_GT(ReadText(Path("target.txt")).size(), 100u);
    r = Run(With(args, "link"));  // and again, replacing the target
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(Path("link")));
    EXPECT_EQ(Entries(), (std::vector<std::string>{"link", "target.txt"}));
    fs::remove(Path("link"));
    fs::remove(Path("target.txt"));
    // A directory, a read-only file (even for root), a missing directory: exit 2, untouched.
    fs::create_directory(Path("sub"));
    ExpectBadInput(With(args, "sub"), "cannot write 'sub': it is a directory");
    ExpectBadInput(With(args, "sub/"), "cannot write 'sub/': it names a directory");
    fs::remove(Path("sub"));
    std::ofstream(Path("ro.txt")) << "keep\n";
    fs::permissions(Path("ro.txt"), fs::perms::owner_read | fs::perms::group_read);
    ExpectBadInput(With(args, "ro.txt"), "cannot write 'ro.txt': it is a read-only file");
    EXPECT_EQ(ReadText(Path("ro.txt")), "keep\n");
    fs::remove(Path("ro.txt"));
    ExpectBadInput(With(args, "missing/x"), "directory 'missing' does not exist");
    // A writable existing file keeps its permission bits when replaced.
    std::ofstream(Path("mode.txt")) << "old\n";
    fs::permissions(Path("mode.txt"), fs::perms::owner_read | fs::perms::owner_write |
                                          fs::perms::others_read);
    r = Run(With(args, "mode.txt"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(fs::status(Path("mode.txt")).permissions(),
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
    fs::remove(Path("mode.txt"));
    EXPECT_TRUE(Entries().empty());
  }
}

TEST_F(Hardening, SeveralOutputsAreWrittenAllOrNothing) {
  const std::vector<std::string> base{"continue", "simplest_walker", "--param", "slope", "--to",
                                      "0.0095", "--max-points", "3", "--out", "ok.csv"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ExpectBadInput(with({"--plot", "p.svg", "--plot-y", "bogus"}),
                 "unknown plot quantity 'bogus' for --plot-y");
  ExpectBadInput(with({"--plot", "missing/p.svg"}), "directory 'missing' does not exist");
  ExpectBadInput(with({"--plot", "ok.csv"}), "--out and --plot both name 'ok.csv'");
  ExpectBadInput(with({"--save", "./ok.csv"}), "--out and --save both name './ok.csv'");
  std::ofstream(Path("ro.json")) << "{}\n";
  fs::permissions(Path("ro.json"), fs::perms::owner_read);
  ExpectBadInput(with({"--save", "ro.json"}), "it is a read-only file");
  fs::remove(Path("ro.json"));
  // A FIFO without a reader fails after the computation: still nothing else is written.
  ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0644), 0);
  const Result r = Run(with({"--plot", "p.svg", "--save", "fifo"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Entries(), std::vector<std::string>{"fifo"});
  fs::remove(Path("fifo"));
  const Result ok = Run(with({"--plot", "p.svg", "--save", "b.json"}));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(Entries(), (std::vector<std::string>{"b.json", "ok.csv", "p.svg"}));
}

TEST_F(Hardening, AStudyThatFailsPartWayLeavesNothing) {
  std::ofstream(Path("s.toml")) << "model = \"simplest_walker\"\n"
                                   "[[jobs]]\nkind = \"find_cycle\"\nname = \"cycle\"\n"
                                   "[[jobs]]\nkind = \"simulate\"\nname = \"walk\"\n";
  // An output that is a directory is found before any job runs.
  fs::create_directories(Path("res/walk.csv"));
  ExpectBadInput({"study", "s.toml", "--out", "res"}, "cannot write 'res/walk.csv': it is a directory");
  EXPECT_EQ(Entries(), (std::vector<std::string>{"res", "s.toml"}));
  EXPECT_TRUE(fs::is_empty(Path("res/walk.csv")));
  EXPECT_EQ(std::distance(fs::directory_iterator(Path("res")), fs::directory_iterator()), 1);
  fs::remove_all(Path("res"));
  // A write that fails part-way (files limited to one block, SIGXFSZ ignored): exit 2, and the folder
  // this run made is gone again, temporaries included.
  const Result r = Run({"study", "s.toml", "--out", "new"}, "", "trap '' XFSZ; ulimit -f 1; ");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.err_lines.size(), 1u) << r.err;
  EXPECT_THAT(r.err_lines[0], HasSubstr("large"));
  EXPECT_EQ(Entries(), std::vector<std::string>{"s.toml"});
  // The same study without the limit succeeds.
  const Result ok = Run({"study", "s.toml", "--out", "new"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(Path("new/summary.json")));
}

TEST_F(Hardening, AFailedWriteToStdoutIsAFailure) {
  std::ofstream(Path("s.toml")) << "model = \"rimless_wheel\"\n[[jobs]]\nkind = \"simulate\"\n";
  for (const auto& [sub, base] : BaseCommands()) {
    for (const bool json : {false, true}) {
      std::vector<std::string> args = base;
      if (json) args.push_back("--json");
      SCOPED_TRACE(sub + (json ? " --json" : ""));
      const Result r = Run(args, " > /dev/full");
      EXPECT_NE(r.exit_code, 0);
      EXPECT_NE(r.exit_code, -1);  // not a crash
      ASSERT_FALSE(r.err_lines.empty());
      EXPECT_THAT(r.err_lines.back(),
                  HasSubstr("error: cannot write the output to stdout"));
    }
  }
  const Result help = Run({"simulate", "--help"}, " > /dev/full");
  EXPECT_NE(help.exit_code, 0);
}

TEST_F(Hardening, FailedSearchesPrintOnlyHybridgaitLinesOnStderr) {
  // Guesses from which the walker falls, or the search wanders off: Ceres meets failing strides.
  const std::vector<std::vector<std::string>> searches{
      {"find-cycle", "simplest_walker", "--init", "theta=0.5"},
      {"find-cycle", "simplest_walker", "--init", "theta=0.3", "--init", "dtheta=-0.1"},
      {"find-cycle", "passive_biped", "--init", "gamma=0.6", "--floquet", "none"},
      {"find-cycle", "compass_gait", "--init", "theta_st=-0.6", "--floquet", "none"},
      {"find-cycle", "rimless_wheel", "--set", "slope=-0.3"},
      {"find-cycle", "simplest_walker", "--max-iterations", "1", "--init", "theta=0.25"},
  };
  for (const auto& args : searches) {
    const Result r = Run(args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
    for (const std::string& line : r.err_lines) {
      EXPECT_THAT(line, StartsWith("[hybridgait]")) << "in: " << r.err;
    }
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("InitGoogleLogging")));
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Defects found by trying the command line as a new user would, each kept fixed here.

// Every model and integrator through every sampled output path for two strides: `simulate --out`
// and `animate` (from the default state and, for the quadruped, whose clock-driven stride end can
// fall on a sample time, from its cycle).
TEST_F(Hardening, TwoStridesSampleThroughEveryOutputPath) {
  const Result models = Run({"models", "--json"});
  ASSERT_EQ(models.exit_code, 0) << models.err;
  const Json listed = Json::parse(models.out);
  std::vector<std::string> names;
  for (const Json& m : listed["models"]) names.push_back(m["name"].get<std::string>());
  ASSERT_GE(names.size(), 7u);
  for (const std::string& model : names) {
    for (const char* method : {"adams", "bdf", "dopri5"}) {
      SCOPED_TRACE(model + " " + method);
      const Result s = Run({"simulate", model, "--strides", "2", "--method", method, "--out",
                            "s.csv", "--output-interval", "0.01", "--json"});
      ASSERT_EQ(s.exit_code, 0) << s.err;
      const Json doc = Json::parse(s.out);
      EXPECT_EQ(doc["strides"], 2) << s.out;
      const std::vector<std::string> rows = hybridgait::testing::SplitLines(ReadText(Path("s.csv")));
      ASSERT_GE(rows.size(), 3u);
      // The last row is at the end of the second stride.
      EXPECT_DOUBLE_EQ(std::stod(rows.back().substr(0, rows.back().find(','))), doc["t_final"].get<double>());
      std::vector<std::vector<std::string>> animations{
          {"animate", model, "--strides", "2", "--method", method, "--out", "a.svg"}};
      if (model == "bounding_quadruped") {
        animations.push_back({"animate", model, "--strides", "2", "--method", method,
                              "--from-cycle", "--out", "c.svg"});
      }
      for (const auto& args : animations) {
        const Result a = Run(args);
        EXPECT_EQ(a.exit_code, 0) << args.back() << ": " << a.err;
        EXPECT_THAT(ReadText(Path(args.back())), HasSubstr("<svg"));
      }
    }
  }
}

// A resumed branch goes on the way its last two points go: a --to behind its end is refused
// before any work, with the two ways to get there.
TEST_F(Hardening, ResumingTowardsATargetBehindTheBranchIsRefused) {
  const Result saved = Run({"continue", "simplest_walker", "--param", "slope", "--from", "0.009",
                            "--to", "0.0095", "--save", "b.json"});
  ASSERT_EQ(saved.exit_code, 0) << saved.err;
  ExpectBadInput({"continue", "simplest_walker", "--param", "slope", "--to", "0.005", "--resume",
                  "b.json"},
                 "--to 0.005 lies behind the end of the branch in b.json, which goes on towards "
                 "larger slope from 0.0095; give a --to above 0.0095, or start a new branch with "
                 "--from 0.009 --to 0.005 without --resume");
  const Result ahead = Run({"continue", "simplest_walker", "--param", "slope", "--to", "0.0097",
                            "--resume", "b.json", "--max-points", "4", "--json"});
  EXPECT_TRUE(ahead.exit_code == 0 || ahead.exit_code == 3) << ahead.err;
  const Json doc = Json::parse(ahead.out);
  EXPECT_GT(doc["points"].back()["value"].get<double>(), 0.0095);
}

// Work is bounded per job before it starts (a grid of strides), and a stride's integrator steps
// per stride (tests/sim: max_steps over all of a stride's events).
TEST_F(Hardening, GridWorkIsBoundedBeforeTheJobStarts) {
  std::ofstream(Path("o.toml"))
      << "model = \"simplest_walker\"\n[[jobs]]\nkind = \"orbit_diagram\"\n"
         "x = {param = \"slope\", from = 0.009, to = 0.019, n = 100000}\n"
         "transient_strides = 1000000\nrecorded_strides = 100000\n";
  ExpectBadInput({"study", "o.toml"},
                 "o.toml:2: jobs\\[0\\]: the job would simulate up to 1\\.1e\\+11 strides "
                 "\\(100000 points x 1100000\\), more than the limit of 1e\\+09; use fewer points or "
                 "fewer strides per point");
  EXPECT_EQ(Entries(), std::vector<std::string>{"o.toml"});
}

// A study's folder follows the output-path rules of --out: a read-only index.html or a directory
// in the way is refused before any job runs; a symbolic link is written through and stays a link;
// a FIFO without a reader is an error, not turned into a regular file.
TEST_F(Hardening, StudyFoldersFollowTheOutputPathRules) {
  std::ofstream(Path("s.toml")) << "model = \"simplest_walker\"\n[[jobs]]\nkind = \"simulate\"\n"
                                   "name = \"walk\"\n";
  fs::create_directories(Path("d"));
  std::ofstream(Path("d/index.html")) << "mine\n";
  fs::permissions(Path("d/index.html"), fs::perms::owner_read);
  ExpectBadInput({"study", "s.toml", "--out", "d"}, "cannot write 'd/index.html': it is a read-only file");
  EXPECT_EQ(ReadText(Path("d/index.html")), "mine\n");
  fs::permissions(Path("d/index.html"), fs::perms::owner_read | fs::perms::owner_write);
  fs::remove(Path("d/index.html"));
  fs::create_directories(Path("d/index.html"));
  ExpectBadInput({"study", "s.toml", "--out", "d"}, "cannot write 'd/index.html': it is a directory");
  EXPECT_TRUE(fs::is_directory(Path("d/index.html")));
  fs::remove(Path("d/index.html"));
  std::ofstream(Path("target.csv")) << "old\n";
  fs::create_symlink("../target.csv", Path("d/walk.csv"));
  const Result linked = Run({"study", "s.toml", "--out", "d"});
  ASSERT_EQ(linked.exit_code, 0) << linked.err;
  EXPECT_TRUE(fs::is_symlink(Path("d/walk.csv")));
  EXPECT_THAT(ReadText(Path("target.csv")), StartsWith("t,"));
  fs::remove(Path("d/walk.csv"));
  ASSERT_EQ(::mkfifo(Path("d/walk.csv").c_str(), 0644), 0);
  const Result fifo = Run({"study", "s.toml", "--out", "d"});
  EXPECT_EQ(fifo.exit_code, 2) << fifo.err;
  EXPECT_EQ(fs::status(Path("d/walk.csv")).type(), fs::file_type::fifo);
}

// A damaged checkpoint is refused with exit 2 before anything runs or is removed; a FIFO in its
// place does not block; a record field of the wrong type is bad input, not an internal error.
TEST_F(Hardening, DamagedCheckpointsAreRefusedAndNothingIsRemoved) {
  std::ofstream(Path("b.toml"))
      << "model = \"simplest_walker\"\n[[jobs]]\nkind = \"find_cycle\"\nname = \"cycle\"\n"
         "[[jobs]]\nkind = \"basin\"\nname = \"basin\"\nstart = \"cycle\"\nrelative = true\n"
         "x = {state = \"theta\", from = -0.01, to = 0.01, n = 2}\n"
         "y = {state = \"dtheta\", from = -0.01, to = 0.01, n = 2}\nmax_strides = 4\n"
         "max_period = 2\n";
  const Result first = Run({"study", "b.toml", "--out", "d", "-q"});
  ASSERT_TRUE(first.exit_code == 0 || first.exit_code == 3) << first.err;
  const std::string cycle = ReadText(Path("d/cycle.json")), summary = ReadText(Path("d/summary.json"));
  ASSERT_FALSE(cycle.empty());
  const auto expect_refused = [&](const std::string& what) {
    SCOPED_TRACE(what);
    ExpectBadInput({"study", "b.toml", "--out", "d", "--resume", "-q"},
                   "the checkpoint 'd/basin.checkpoint' " + what);
    EXPECT_EQ(ReadText(Path("d/cycle.json")), cycle);
    EXPECT_EQ(ReadText(Path("d/summary.json")), summary);
  };
  std::ofstream(Path("d/basin.checkpoint")) << "garbage\n";
  expect_refused("has a damaged header line");
  std::ofstream(Path("d/basin.checkpoint"))
      << "{\"checkpoint\":\"basin\",\"job\":\"basin\",\"model\":\"simplest_walker\"}\ngarbage\n";
  expect_refused("has a damaged line");
  std::ofstream(Path("d/basin.checkpoint")) << "{\"checkpoint\":\"sweep\"}\n";
  expect_refused("is not the checkpoint of job 'basin' \\(basin of model simplest_walker\\)");
  fs::remove(Path("d/basin.checkpoint"));
  ASSERT_EQ(::mkfifo(Path("d/basin.checkpoint").c_str(), 0644), 0);
  expect_refused("is not a regular file");
  fs::remove(Path("d/basin.checkpoint"));
  // A checkpoint of this job (the run killed by the test hook after its first point), with the
  // point's stride count retyped as a string.
  const Result killed = Run({"study", "b.toml", "--out", "k", "-q"}, "",
                            "export HYBRIDGAIT_TEST_KILL_AFTER_POINTS=1; ");
  ASSERT_EQ(killed.exit_code, 137) << killed.err;
  const std::string checkpoint = ReadText(Path("k/basin.checkpoint"));
  const std::string retyped = std::regex_replace(checkpoint, std::regex("\"strides\":([0-9]+)"),
                                                 "\"strides\":\"$1\"");
  ASSERT_NE(retyped, checkpoint);
  std::ofstream(Path("k/basin.checkpoint")) << retyped;
  ExpectBadInput({"study", "b.toml", "--out", "k", "--resume", "-q"},
                 "the checkpoint 'k/basin.checkpoint' has a record with a field of the wrong type");
}

// All or nothing also when stdout cannot be written: the files a command wrote are undone (a new
// one removed, a replaced one back to what it was, a study folder this run made gone).
TEST_F(Hardening, AFailedWriteToStdoutUndoesTheCommandsFiles) {
  std::ofstream(Path("s.toml")) << "model = \"simplest_walker\"\n[[jobs]]\nkind = \"simulate\"\n";
  std::ofstream(Path("old.csv")) << "old\n";
  const std::vector<std::vector<std::string>> commands{
      {"simulate", "simplest_walker", "--out", "new.csv"},
      {"simulate", "simplest_walker", "--out", "old.csv"},
      {"animate", "simplest_walker", "--strides", "1", "--out", "a.svg"},
      {"study", "s.toml", "--out", "folder"},
  };
  for (const auto& args : commands) {
    SCOPED_TRACE(args[0] + " " + args.back());
    const Result r = Run(args, " > /dev/full");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    ASSERT_EQ(r.err_lines.size(), 1u) << r.err;
    EXPECT_THAT(r.err_lines[0], HasSubstr("cannot write the output to stdout"));
    EXPECT_EQ(Entries(), (std::vector<std::string>{"old.csv", "s.toml"}));
    EXPECT_EQ(ReadText(Path("old.csv")), "old\n");
  }
  // The same commands with a stdout that works write their files.
  const Result ok = Run({"simulate", "simplest_walker", "--out", "old.csv"}, " > /dev/null");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ReadText(Path("old.csv")), StartsWith("t,"));
}

// SIGINT and SIGTERM stop the work between strides: exit 128 + the signal, one line, no output
// file, nothing on stdout, no temporary file, no ffmpeg left running.
TEST_F(Hardening, InterruptsStopTheWorkAndLeaveNothing) {
  fs::create_directories(Path("tmp"));
  // Python starts the command with SIGINT at its default (a shell's background job ignores it);
  // the command's stdout goes to out.txt, its stderr to err.txt.
  const auto interrupted = [&](const std::vector<std::string>& args, const char* signal_name) {
    std::string list;
    for (const std::string& a : args) list += "'" + a + "',";
    const std::string script =
        "import os, signal, subprocess, sys, time\n"
        "p = subprocess.Popen(['" HYBRIDGAIT_CLI_PATH "', " + list + "], stdout=open('out.txt', 'w'),"
        " stderr=open('err.txt', 'w'), env=dict(os.environ, TMPDIR='" + Path("tmp") + "'))\n"
        "time.sleep(1.5)\n"
        "p.send_signal(signal." + signal_name + ")\n"
        "sys.exit(p.wait(timeout=60))\n";
    std::ofstream(Path("run.py")) << script;
    Result r = Run({}, "", "cd " + ShellQuote(dir_) + " && /usr/bin/python3 run.py; exit $?; ");
    r.err = ReadText(Path("err.txt"));
    r.err_lines = hybridgait::testing::SplitLines(r.err);
    return r;
  };
  for (const auto& [name, code] : {std::pair{"SIGINT", 130}, std::pair{"SIGTERM", 143}}) {
    SCOPED_TRACE(name);
    const Result r = interrupted({"simulate", "simplest_walker", "--strides", "1000000", "--out",
                                  "long.csv", "--output-interval", "100"},
                                 name);
    EXPECT_EQ(r.exit_code, code) << r.err;
    ASSERT_EQ(r.err_lines.size(), 1u) << r.err;
    EXPECT_THAT(r.err_lines[0], HasSubstr(std::string("interrupted by ") + name));
    EXPECT_EQ(Entries(), (std::vector<std::string>{"err.txt", "out.txt", "run.py", "tmp"}));
    EXPECT_EQ(ReadText(Path("out.txt")), "");
  }
  // An optimizer stops at the interrupt rather than counting every later evaluation as a point
  // without a gait, and prints no result.
  const Result optimize = interrupted({"optimize", "bounding_quadruped", "--vary", "sinalphaF_1",
                                       "--max-evals", "100000", "-q", "--json"},
                                      "SIGTERM");
  EXPECT_EQ(optimize.exit_code, 143) << optimize.err;
  ASSERT_EQ(optimize.err_lines.size(), 1u) << optimize.err;
  EXPECT_THAT(optimize.err_lines[0], HasSubstr("interrupted by SIGTERM"));
  EXPECT_EQ(ReadText(Path("out.txt")), "");
  if (!std::getenv("PATH") || std::system("command -v ffmpeg > /dev/null") != 0) return;
  const Result gif = interrupted({"animate", "bounding_quadruped", "--strides", "40", "--out", "x.gif"},
                                 "SIGTERM");
  EXPECT_EQ(gif.exit_code, 143) << gif.err;
  EXPECT_EQ(Entries(), (std::vector<std::string>{"err.txt", "out.txt", "run.py", "tmp"}));
  EXPECT_TRUE(fs::is_empty(Path("tmp")));  // ffmpeg's scratch folder is gone: ffmpeg has ended
}

TEST_F(Hardening, VersionAndMessagesForNewUsers) {
  const Result v = Run({"--version"});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_THAT(v.out, ::testing::MatchesRegex("hybridgait [0-9]+\\.[0-9]+\\.[0-9]+\n"));
  // A byte that is not part of a whole UTF-8 character is shown as \xNN, never echoed alone.
  ExpectBadInput({"simulate", "simplest_walker", "--set", std::string("slope=0.02\xC3")},
                 "unexpected '\\\\xC3' after '0.02'");
}
