// Seeded fuzzing of the command line, in-process (RunCommandLine with RunControl::check_only, so
// every input goes through the same parsing and checks as a real run, but nothing is computed or
// written): 10^4 generated command lines and 10^4 mutated study files per run (by default), plus every input in
// tests/cli/corpus/ (inputs that once failed, kept as regression tests). For every input: exit 0 or
// 2, never 1 (an internal error), a crash or a sanitizer report; on 2 exactly one stderr line
// "hybridgait ...: error: ..."; nothing is written to the file system.
//
// HYBRIDGAIT_FUZZ_SEED (environment) replaces the fixed seed and HYBRIDGAIT_FUZZ_CASES the number
// of cases per generator (the first N of the same sequence; .ci/run's sanitizer pass runs fewer,
// as a case costs about 18 times as much under ASan and UBSan); a failing input is printed in the
// corpus format, to be saved as tests/cli/corpus/<name>.args (or .toml).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.h"
#include "run_command.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs the command line in check-only mode with std::cout and std::cerr captured.
Outcome RunChecked(const std::vector<std::string>& args) {
  std::vector<std::string> storage{"hybridgait"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  Outcome o;
  hybridgait::cli::RunControl control;
  control.check_only = true;
  try {
    o.exit_code = hybridgait::cli::RunCommandLine(static_cast<int>(storage.size()), argv.data(),
                                                  control);
  } catch (...) {
    o.exit_code = -2;  // RunCommandLine must not throw
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  std::cout.clear();
  std::cerr.clear();
  o.out = out.str();
  o.err = err.str();
  return o;
}

std::string CorpusFormat(const std::vector<std::string>& args) {
  std::string text;
  for (const std::string& a : args) text += a + "\n";
  return text;
}

// The contract for one input; returns false (with a gtest failure) if it is broken.
bool CheckOutcome(const std::vector<std::string>& args, const Outcome& o, const std::string& what) {
  const bool code_ok = o.exit_code == 0 || o.exit_code == 2;
  bool lines_ok = true;
  if (o.exit_code == 2) {
    const size_t lines = static_cast<size_t>(std::count(o.err.begin(), o.err.end(), '\n'));
    lines_ok = lines == 1 && o.err.rfind("hybridgait", 0) == 0 &&
               o.err.find(": error: ") != std::string::npos &&
               o.err.find("internal error") == std::string::npos;
  }
  if (code_ok && lines_ok) return true;
  ADD_FAILURE() << what << ": exit " << o.exit_code << ", stderr:\n"
                << o.err << "input (corpus format, one argument per line):\n"
                << CorpusFormat(args);
  return false;
}

class Fuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ + "/s.toml") << kStudy;
    if (const char* seed = std::getenv("HYBRIDGAIT_FUZZ_SEED")) seed_ = std::strtoul(seed, nullptr, 10);
    if (const char* cases = std::getenv("HYBRIDGAIT_FUZZ_CASES")) {
      char* end = nullptr;
      const long n = std::strtol(cases, &end, 10);
      ASSERT_TRUE(*cases != '\0' && *end == '\0' && n >= 1 && n <= 1000000)
          << "HYBRIDGAIT_FUZZ_CASES=" << cases << ": give a whole number of cases from 1 to 10^6";
      cases_ = static_cast<int>(n);
    }
  }
  // The temporary folder holds only what SetUp put there (and `extra`).
  void ExpectNothingWritten(const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::vector<std::string> expected{"s.toml"};
    expected.insert(expected.end(), extra.begin(), extra.end());
    std::sort(names.begin(), names.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected);
  }
  std::string Substitute(const std::string& a) const {
    std::string s = a;
    for (size_t at; (at = s.find("{dir}")) != std::string::npos;) s.replace(at, 5, dir_);
    return s;
  }

  static constexpr const char* kStudy = R"(name = "fuzz"
description = "a study with every job kind"
model = "simplest_walker"
raw_init = false
[set]
slope = 0.009
[init]
theta = 0.2
[integrator]
rtol = 1e-10
atol = 1e-12
t_max = 10
method = "adams"
[[jobs]]
kind = "simulate"
name = "walk"
strides = 2
max_events = 10
output_interval = 0.1
[[jobs]]
kind = "find_cycle"
name = "cycle"
start = "walk"
free = ["theta", "dtheta"]
periodic = ["theta", "dtheta"]
floquet = "exact"
fixed_period = false
strides = 1
max_iterations = 20
residual_tolerance = 1e-10
[[jobs]]
kind = "continue"
start = "cycle"
param = "slope"
to = 0.0095
from = 0.009
step = 0.001
max_step = 0.002
max_points = 3
plot_y = "speed"
[[jobs]]
kind = "optimize"
name = "fast"
objective = "speed"
vary = ["slope"]
bounds = { slope = [0.005, 0.012] }
algorithm = "cobyla"
max_evals = 2
floquet = "none"
)";

  const hybridgait::testing::ScratchDir scratch_{"hybridgait_fuzz"};
  const std::string dir_ = scratch_.path();
  unsigned long seed_ = 20261216;
  int cases_ = 10000;  // per generator
};

TEST_F(Fuzz, GeneratedCommandLines) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed_));
  const std::vector<std::vector<std::string>> bases{
      {"models"},
      {"models", "simplest_walker", "--json"},
      {"check-model", "simplest_walker", "--json"},
      {"simulate", "simplest_walker", "--strides", "2", "--out", "{dir}/o.csv"},
      {"simulate", "bouncing_ball", "--max-events", "5", "--method", "dopri5", "--json"},
      {"find-cycle", "passive_biped", "--floquet", "exact", "--free", "gamma,dgamma"},
      {"find-cycle", "simplest_walker", "--init", "theta=0.2", "--strides", "2", "--fixed-period"},
      {"continue", "simplest_walker", "--param", "slope", "--to", "0.0095", "--max-points", "3",
       "--out", "{dir}/b.csv", "--plot", "{dir}/b.svg", "--save", "{dir}/b.json"},
      {"continue", "compass_gait", "--param", "slope", "--to", "0.06", "--step", "0.001",
       "--plot-y", "theta_st", "--rtol", "1e-9"},
      {"study", "{dir}/s.toml", "--out", "{dir}/res"},
  };
  const std::vector<std::string> options{
      "--set", "--init", "--raw-init", "--strides", "--max-events", "--out", "--output-interval",
      "--rtol", "--atol", "--t-max", "--method", "--json", "--free", "--periodic", "--floquet",
      "--fixed-period", "--max-iterations", "--residual-tolerance", "--param", "--to", "--from",
      "--step", "--max-step", "--max-points", "--plot", "--plot-y", "--save", "--resume", "-v",
      "--plugin", "--help", "-h", "--bogus", "-", "--", "--set=slope=0.01", "--rtol=", "--out="};
  const std::vector<std::string> values{
      "", " ", "nan", "inf", "-inf", "1e999", "-1e999", "-1", "0", "1", "2", "3", "0.5", "1.5",
      "1e-300", "1e300", "1e-10", "1e-16", "1e7", "0x10", "1,5", "2147483648", "-2147483649",
      "99999999999999999999", "slope=0.01", "slope=", "=0.1", "=", "theta=0.2", "theta=nan",
      "gamma=0.3", "bogus=1", "slope=0.01=2", "theta,dtheta", "theta,,dtheta", "phi", "adams",
      "bdf", "dopri5", "rk4", "exact", "fd", "none", "speed", "stride_time", "slope",
      "simplest_walker", "passive_biped", "compass_gait", "rimless_wheel", "bouncing_ball", "x",
      "/dev/null", "/dev/full", "/dev/zero", "/", "/proc/self", "{dir}", "{dir}/", "{dir}/o.csv",
      "{dir}/missing/x.csv", "{dir}/s.toml", "{dir}/b.json", "\xff\xfe", "caf\xc3\xa9",
      std::string(300, 'a'), "-", "--json"};
  const auto pick = [&](const auto& list) -> const auto& {
    return list[std::uniform_int_distribution<size_t>(0, list.size() - 1)(rng)];
  };
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (int n = 0; n < cases_ && failures < 5; ++n) {
    std::vector<std::string> args = pick(bases);
    const int mutations = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int k = 0; k < mutations; ++k) {
      const size_t size = args.size();
      const size_t at = std::uniform_int_distribution<size_t>(0, size)(rng);
      switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
        case 0:  // replace a token by a value
          if (at < size) args[at] = pick(values);
          break;
        case 1:  // insert an option with a value
          args.insert(args.begin() + static_cast<long>(std::min(at, size)),
                      {pick(options), pick(values)});
          break;
        case 2:  // delete a token
          if (at < size) args.erase(args.begin() + static_cast<long>(at));
          break;
        case 3:  // insert a lone option or value
          args.insert(args.begin() + static_cast<long>(std::min(at, size)),
                      (rng() & 1) ? pick(options) : pick(values));
          break;
        default:  // duplicate a token
          if (at < size) args.insert(args.begin() + static_cast<long>(at), args[at]);
          break;
      }
    }
    for (std::string& a : args) a = Substitute(a);
    if (!CheckOutcome(args, RunChecked(args), "command line " + std::to_string(n))) ++failures;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::testing::Test::RecordProperty("seconds", std::to_string(seconds));
  std::cout << cases_ << " command lines in " << seconds << " s (seed " << seed_ << ")\n";
  ExpectNothingWritten();
}

TEST_F(Fuzz, MutatedStudyFiles) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed_ + 1));
  const std::string base = kStudy;
  const std::vector<std::string> fragments{
      "", " ", "\n", "=", "\"", "'", "[", "]", "[[jobs]]\n", "[set]\n", "[init]\n",
      "[integrator]\n", "kind = \"simulate\"\n", "kind = \"continue\"\n", "kind = \"find_cycle\"\n",
      "kind = \"optimize\"\n", "vary = [\"slope\"]\n", "bounds = { slope = [1, 0] }\n",
      "max_evals = 0\n", "algorithm = \"x\"\n", "nan", "inf", "-1", "0", "1e999", "1e-300", "1e300", "2147483648", "true", "\"\"",
      "[\"theta\"]", "[]", "{}", "start = \"walk\"\n", "start = \"nothing\"\n", "name = \"summary\"\n",
      "param = \"slope\"\n", "to = 0.01\n", "plot_y = \"\"\n", "t_max = 1e100\n", "rtol = 0.5\n",
      "strides = 1000000\n", "max_points = 1000000\n", "output_interval = 1e-300\n", "x = 1\n",
      "model = \"passive_biped\"\n", "\xff", "#", "\t", "0x10", "1979-05-27", "[[jobs.x]]\n"};
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  const std::string path = dir_ + "/m.toml";
  for (int n = 0; n < cases_ && failures < 5; ++n) {
    std::string text = base;
    const int mutations = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int k = 0; k < mutations; ++k) {
      const size_t at = std::uniform_int_distribution<size_t>(0, text.size())(rng);
      const size_t len = std::uniform_int_distribution<size_t>(0, 12)(rng);
      const std::string& f =
          fragments[std::uniform_int_distribution<size_t>(0, fragments.size() - 1)(rng)];
      switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: text.insert(at, f); break;
        case 1: text.erase(at, len); break;
        default: text.replace(at, std::min(len, text.size() - at), f); break;
      }
    }
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    const std::vector<std::string> args{"study", path, "--out", dir_ + "/res"};
    const Outcome o = RunChecked(args);
    if (!CheckOutcome(args, o, "study " + std::to_string(n) + ":\n" + text)) ++failures;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << cases_ << " study files in " << seconds << " s (seed " << seed_ + 1 << ")\n";
  ExpectNothingWritten({"m.toml"});
}

TEST_F(Fuzz, Corpus) {
  // Each file is an input that once failed: *.args (one argument per line, {dir} for a scratch
  // folder) or *.toml (a study file, run as 'study FILE --out {dir}/res').
  int inputs = 0;
  for (const auto& e : fs::directory_iterator(HYBRIDGAIT_CORPUS_DIR)) {
    const std::string name = e.path().filename();
    std::vector<std::string> args;
    if (e.path().extension() == ".args") {
      std::ifstream in(e.path());
      for (std::string line; std::getline(in, line);) args.push_back(Substitute(line));
    } else if (e.path().extension() == ".toml") {
      args = {"study", e.path().string(), "--out", dir_ + "/res"};
    } else {
      continue;
    }
    SCOPED_TRACE(name);
    const Outcome o = RunChecked(args);
    CheckOutcome(args, o, name);
    // Each of these was bad input: it must be refused.
    EXPECT_EQ(o.exit_code, 2) << name << ": " << o.err;
    ++inputs;
  }
  EXPECT_GE(inputs, 8);
  ExpectNothingWritten();
}

}  // namespace
