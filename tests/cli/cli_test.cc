// Smoke tests of the hybridgait command line: run the real binary, check exit codes, parse stdout
// as JSON and count the lines on stderr (README, "Command line").
#include <dirent.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/poincare/model_check.h"
#include "run_command.h"

namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using Json = nlohmann::json;

struct Output {
  int exit_code = -1;  // -1: did not exit normally (a crash)
  std::string out;
  std::string err;
  std::vector<std::string> err_lines;
};

using hybridgait::testing::ShellQuote;

std::string ReadFile(const std::string& path) { return hybridgait::testing::ReadFileText(path); }

std::vector<std::string> Lines(const std::string& text) {
  return hybridgait::testing::SplitLines(text);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/hybridgait_cli_test.XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    err_path_ = dir_ + ".stderr";
  }
  void TearDown() override {
    for (const std::string& f : Files()) ::unlink((dir_ + "/" + f).c_str());
    ::rmdir(dir_.c_str());
    ::unlink(err_path_.c_str());
  }

  Output Run(const std::vector<std::string>& args) const {
    std::string command = ShellQuote(HYBRIDGAIT_CLI_PATH);
    for (const std::string& a : args) command += " " + ShellQuote(a);
    const hybridgait::testing::CommandOutput r = hybridgait::testing::RunCommand(command, err_path_);
    Output o;
    o.exit_code = r.exit_code;
    o.out = r.out;
    o.err = r.err;
    o.err_lines = Lines(o.err);
    return o;
  }

  static Json ParseJson(const Output& o) {
    Json j;
    EXPECT_NO_THROW(j = Json::parse(o.out)) << o.out;
    return j;
  }

  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(dir_.c_str())) {
      while (const dirent* e = ::readdir(d)) {
        const std::string n = e->d_name;
        if (n != "." && n != "..") names.push_back(n);
      }
      ::closedir(d);
    }
    return names;
  }

  std::string dir_;
  std::string err_path_;
};

// ---------------------------------------------------------------- choice options

// Each choice flag takes the names of its enum's one table (hybridgait/core/name_table.h): an
// unknown name is refused with exactly the table's message, and the flag's help names every entry.
struct ChoiceFlag {
  std::vector<std::string> command;  // up to the flag
  std::string flag;
  std::string unknown_message;  // the table's UnknownText("bogus", flag)
  std::vector<std::string> names;
};

TEST_F(CliTest, ChoiceFlagsTakeTheNamesOfTheirTable) {
  using namespace hybridgait;
  const auto flag = [](std::vector<std::string> command, const std::string& f, const auto& table) {
    return ChoiceFlag{std::move(command), f, table.UnknownText("bogus", f), table.Names()};
  };
  const std::vector<ChoiceFlag> flags{
      flag({"simulate", "simplest_walker"}, "--method", kIntegratorMethods),
      flag({"find-cycle", "simplest_walker"}, "--method", kIntegratorMethods),
      flag({"find-cycle", "simplest_walker"}, "--floquet", kFloquetChoices),
      flag({"optimize", "simplest_walker", "--vary", "slope", "--objective", "speed"}, "--floquet",
           kFloquetChoices),
      flag({"optimize", "simplest_walker", "--vary", "slope", "--objective", "speed"},
           "--algorithm", kOptimizeAlgorithms),
      flag({"optimize", "simplest_walker", "--vary", "slope", "--objective", "speed"},
           "--periodicity", kPeriodicityFormulations),
      flag({"curve", "compass_gait", "--param", "mh", "--to", "11", "--with", "slope"}, "--type",
           kCurveTypes),
  };
  for (const ChoiceFlag& c : flags) {
    SCOPED_TRACE(c.command.front() + " " + c.flag);
    std::vector<std::string> args = c.command;
    args.insert(args.end(), {c.flag, "bogus"});
    const Output o = Run(args);
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.err, "hybridgait " + c.command.front() + ": error: " + c.unknown_message + "\n");
    const Output help = Run({c.command.front(), "--help"});
    ASSERT_EQ(help.exit_code, 0) << help.err;
    const size_t at = help.out.find(c.flag + " ");
    ASSERT_NE(at, std::string::npos) << help.out;
    const std::string text = help.out.substr(at, help.out.find("\n  -", at + 1) - at);
    for (const std::string& name : c.names) EXPECT_THAT(text, HasSubstr(name)) << text;
  }
}

// ---------------------------------------------------------------- models

TEST_F(CliTest, ModelsJsonListsEveryBuiltinModelWithItsLayouts) {
  const Output o = Run({"models", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  const Json j = ParseJson(o);
  const std::vector<std::string> expected = hybridgait::BuiltinModels().Names();
  ASSERT_FALSE(expected.empty());
  std::vector<std::string> names;
  for (const Json& m : j["models"]) {
    names.push_back(m["name"]);
    SCOPED_TRACE(m["name"].get<std::string>());
    const auto model = hybridgait::BuiltinModels().Create(m["name"]);
    ASSERT_EQ(m["continuous_states"].size(), static_cast<size_t>(model->ny()));
    ASSERT_EQ(m["parameters"].size(), static_cast<size_t>(model->np()));
    ASSERT_EQ(m["events"].size(), static_cast<size_t>(model->ne()));
    for (int i = 0; i < model->np(); ++i) {
      const Json& p = m["parameters"][static_cast<size_t>(i)];
      EXPECT_EQ(p["name"], model->parameters()[i].name);
      EXPECT_EQ(p["unit"], model->parameters()[i].unit);
      EXPECT_EQ(p["default"].get<double>(), model->parameters()[i].default_value);
      EXPECT_TRUE(p["description"].is_string());
    }
    for (const Json& s : m["continuous_states"]) {
      for (const char* key : {"name", "unit", "default", "description"}) {
        EXPECT_TRUE(s.contains(key)) << key;
      }
    }
    EXPECT_TRUE(m["discrete_states"].is_array());
    for (const Json& e : m["events"]) {
      EXPECT_TRUE(e["name"].is_string());
      EXPECT_THAT(e["direction"].get<std::string>(), ContainsRegex("^(rising|falling|either)$"));
    }
    for (const char* key : {"free", "periodic", "dependent"}) {
      EXPECT_TRUE(m["section"][key].is_array()) << key;
    }
  }
  EXPECT_EQ(names, expected);
}

TEST_F(CliTest, ModelsTableNamesEveryModel) {
  const Output o = Run({"models"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const std::string& name : hybridgait::BuiltinModels().Names()) {
    EXPECT_THAT(o.out, HasSubstr(name + ": "));
  }
  EXPECT_THAT(o.out, HasSubstr("slope"));
}

TEST_F(CliTest, ModelsFiltersByNameAndRejectsUnknown) {
  const Json j = ParseJson(Run({"models", "simplest_walker", "--json"}));
  ASSERT_EQ(j["models"].size(), 1u);
  EXPECT_EQ(j["models"][0]["name"], "simplest_walker");
  const Output bad = Run({"models", "simplest_walke"});
  EXPECT_EQ(bad.exit_code, 2);
  ASSERT_EQ(bad.err_lines.size(), 1u) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("unknown model 'simplest_walke'; known: "));
  EXPECT_THAT(bad.err, HasSubstr("simplest_walker"));
}

// ---------------------------------------------------------------- check-model

TEST_F(CliTest, CheckModelPassesEveryCheckOfABuiltinModel) {
  const Output o = Run({"check-model", "simplest_walker", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  const Json j = ParseJson(o);
  EXPECT_EQ(j["model"], "simplest_walker");
  EXPECT_EQ(j["passed"], true);
  EXPECT_EQ(j["failed"], 0);
  std::vector<std::string> names;
  for (const Json& c : j["checks"]) {
    names.push_back(c["name"]);
    EXPECT_EQ(c["status"], "passed") << c.dump();
    EXPECT_TRUE(c["title"].is_string());
  }
  EXPECT_EQ(names, hybridgait::ModelCheckNames());
}

TEST_F(CliTest, CheckModelNamesTheFailingCheckOfAModelFileAndItsFix) {
  // compass_gait.toml with its heelstrike declared falling: the stride never ends.
  std::string text = ReadFile(HYBRIDGAIT_CORPUS_DIR "/../../../models/files/compass_gait.toml");
  const std::string rising = "direction = \"rising\"";
  ASSERT_NE(text.find(rising), std::string::npos);
  text.replace(text.find(rising), rising.size(), "direction = \"falling\"");
  const std::string file = dir_ + "/falling.toml";
  std::ofstream(file) << text;
  const Output table = Run({"check-model", file});
  EXPECT_EQ(table.exit_code, 3) << table.out << table.err;
  EXPECT_THAT(table.out, HasSubstr("check-model compass_gait_file: 9 checks, 1 failed"));
  EXPECT_THAT(table.out, HasSubstr("one_stride failed: one stride from the default state "
                                   "stopped: no_event_before_t_max"));
  EXPECT_THAT(table.out, HasSubstr("  fix: the default state must start a stride"));
  ASSERT_EQ(table.err_lines.size(), 1u) << table.err;
  EXPECT_EQ(table.err_lines[0],
            "hybridgait check-model: 1 of 9 checks failed for compass_gait_file: one_stride");
  const Json j = ParseJson(Run({"check-model", file, "--json"}));
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["failed"], 1);
  for (const Json& c : j["checks"]) {
    EXPECT_EQ(c["status"], c["name"] == "one_stride" ? "failed" : "passed") << c.dump();
  }
  // The same file with its direction right passes.
  EXPECT_EQ(Run({"check-model", HYBRIDGAIT_CORPUS_DIR "/../../../models/files/compass_gait.toml"})
                .exit_code,
            0);
}

TEST_F(CliTest, CheckModelRefusesAnUnknownModel) {
  const Output o = Run({"check-model", "simplest_walke"});
  EXPECT_EQ(o.exit_code, 2);
  ASSERT_EQ(o.err_lines.size(), 1u) << o.err;
  EXPECT_THAT(o.err, HasSubstr("unknown model 'simplest_walke'; known: "));
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_EQ(Run({"check-model"}).exit_code, 2);
}

// ---------------------------------------------------------------- simulate

TEST_F(CliTest, SimulateJsonHasTheContractFields) {
  const Output o = Run({"simulate", "simplest_walker", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  const Json j = ParseJson(o);
  for (const char* key : {"model", "parameters", "initial_state", "status", "strides", "events",
                          "final_state", "final_discrete_state", "counters", "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["model"], "simplest_walker");
  EXPECT_EQ(j["parameters"]["slope"].get<double>(), 0.009);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["strides"], 1);
  ASSERT_EQ(j["events"].size(), 1u);
  const Json& e = j["events"][0];
  EXPECT_EQ(e["name"], "heelstrike");
  EXPECT_EQ(e["index"], 0);
  EXPECT_EQ(e["simultaneous"], false);
  for (const char* key : {"y_minus", "y_plus", "z_minus", "z_plus"}) {
    EXPECT_TRUE(e[key].is_object()) << key;
  }
  // Garcia et al. 1998: the default state is the published stable fixed point, so one stride
  // returns to it (to the integration tolerance), and the heelstrike swaps the legs.
  for (const char* name : {"theta", "dtheta", "phi", "dphi"}) {
    EXPECT_NEAR(j["final_state"][name].get<double>(), j["initial_state"][name].get<double>(), 1e-7)
        << name;
    EXPECT_EQ(j["final_state"][name], e["y_plus"][name]) << name;
  }
  EXPECT_DOUBLE_EQ(e["y_plus"]["theta"].get<double>(), -e["y_minus"]["theta"].get<double>());
  EXPECT_NEAR(e["time"].get<double>(), 3.88, 0.01);  // the README's example stride time
  EXPECT_TRUE(j["final_discrete_state"].is_object());
  for (const char* key : {"steps", "rhs_evals", "root_evals"}) {
    EXPECT_GT(j["counters"][key].get<long>(), 0) << key;
  }
  EXPECT_TRUE(j["message"].is_string());
}

TEST_F(CliTest, SimulateSeveralStridesWithSetValues) {
  const Output o = Run({"simulate", "rimless_wheel", "--strides", "3", "--set", "slope=0.1",
                        "--json", "--rtol", "1e-9", "--atol=1e-11"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = ParseJson(o);
  EXPECT_EQ(j["parameters"]["slope"].get<double>(), 0.1);
  EXPECT_EQ(j["strides"], 3);
  ASSERT_EQ(j["events"].size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j["events"][static_cast<size_t>(k)]["stride"], k);
  EXPECT_EQ(j["options"]["rtol"].get<double>(), 1e-9);
  EXPECT_EQ(j["options"]["atol"].get<double>(), 1e-11);
}

TEST_F(CliTest, EveryIntegratorReproducesTheWalkerFixedPoint) {
  for (const char* method : {"adams", "bdf", "dopri5"}) {
    const Output o = Run({"simulate", "simplest_walker", "--method", method, "--json"});
    ASSERT_EQ(o.exit_code, 0) << method << ": " << o.err;
    const Json j = ParseJson(o);
    EXPECT_NEAR(j["final_state"]["theta"].get<double>(), 0.20031090049483, 1e-8) << method;
    EXPECT_NEAR(j["final_state"]["dtheta"].get<double>(), -0.19983247291764, 1e-8) << method;
  }
}

TEST_F(CliTest, SimulateTable) {
  const Output o = Run({"simulate", "simplest_walker", "--strides", "2"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("status completed, 2 of 2 strides completed"));
  EXPECT_THAT(o.out, HasSubstr("heelstrike"));
  EXPECT_THAT(o.out, HasSubstr("final state: theta = "));
  EXPECT_THAT(o.out, HasSubstr("counters: steps "));
}

TEST_F(CliTest, SimulateOutWritesSamplesCsv) {
  const std::string path = dir_ + "/walk.csv";
  const Output o = Run({"simulate", "simplest_walker", "--out", path, "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = ParseJson(o);
  EXPECT_EQ(Files(), std::vector<std::string>{"walk.csv"});  // no temporary left behind
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_GT(lines.size(), 300u);  // 3.88 time units at the default interval 0.01
  EXPECT_EQ(lines[0], "t,theta,dtheta,phi,dphi");
  EXPECT_EQ(j["out"]["rows"].get<size_t>(), lines.size() - 1);
  double t0, theta0;
  ASSERT_EQ(std::sscanf(lines[1].c_str(), "%lf,%lf", &t0, &theta0), 2);
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(theta0, j["initial_state"]["theta"].get<double>());  // %.17g round-trips exactly
  double t_last;
  ASSERT_EQ(std::sscanf(lines.back().c_str(), "%lf", &t_last), 1);
  EXPECT_NEAR(t_last, j["t_final"].get<double>(), 1e-12);

  const std::string coarse = dir_ + "/coarse.csv";
  ASSERT_EQ(
      Run({"simulate", "simplest_walker", "--out", coarse, "--output-interval", "0.5"}).exit_code,
      0);
  const size_t coarse_rows = Lines(ReadFile(coarse)).size() - 1;
  EXPECT_GE(coarse_rows, 8u);  // 0, 0.5, ..., 3.5 plus both sides of the heelstrike
  EXPECT_LE(coarse_rows, 12u);
}

TEST_F(CliTest, VerboseLogsToStderrOnly) {
  const Output o = Run({"-v", "simulate", "simplest_walker", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(ParseJson(o)["status"], "completed");
  EXPECT_THAT(o.err, HasSubstr("[debug]"));
  EXPECT_EQ(Run({"simulate", "simplest_walker", "--json", "-v"}).exit_code, 0);
}

TEST_F(CliTest, HelpExitsZero) {
  const Output o = Run({"simulate", "--help"});
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_THAT(o.out, HasSubstr("--strides"));
  EXPECT_THAT(o.out, HasSubstr("--t-max"));
}

// ---------------------------------------------------------------- numerical failure: exit 3

TEST_F(CliTest, FallingWalkerExitsThreeWithStatus) {
  const std::string path = dir_ + "/fall.csv";
  const Output o =
      Run({"simulate", "simplest_walker", "--init", "dtheta=-0.01", "--json", "--out", path});
  EXPECT_EQ(o.exit_code, 3) << o.err;
  const Json j = ParseJson(o);
  EXPECT_NE(j["status"], "completed");
  EXPECT_EQ(j["strides"], 0);
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr("fell"));
  // The section's dependent coordinates were completed from the given dtheta.
  const double theta = j["initial_state"]["theta"];
  EXPECT_DOUBLE_EQ(j["initial_state"]["dphi"].get<double>(), (1 - std::cos(2 * theta)) * -0.01);
  // The trajectory up to the fall is still written, complete.
  EXPECT_TRUE(j["out"]["written"].get<bool>());
  EXPECT_EQ(Lines(ReadFile(path)).size(), j["out"]["rows"].get<size_t>() + 1);

  const Output steep = Run({"simulate", "simplest_walker", "--set", "slope=0.3"});
  EXPECT_EQ(steep.exit_code, 3);
  EXPECT_THAT(steep.out, HasSubstr("status no_event_before_t_max"));
  EXPECT_THAT(steep.out, HasSubstr("message: "));

  const Json bounce = ParseJson(Run({"simulate", "bouncing_ball", "--strides", "1000", "--json"}));
  EXPECT_EQ(bounce["status"], "chatter");
}

// ---------------------------------------------------------------- find-cycle

TEST_F(CliTest, FindCycleSimplestWalkerMatchesGarcia) {
  const Output o = Run({"find-cycle", "simplest_walker", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = ParseJson(o);
  for (const char* key : {"model", "parameters", "converged", "residual", "iterations", "state",
                          "discrete_state", "stride_time", "floquet", "events", "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["converged"], true);
  EXPECT_LT(j["residual"].get<double>(), 1e-9);
  // Garcia et al. 1998, slope 0.009: the stable (long-period) gait.
  EXPECT_NEAR(j["state"]["theta"].get<double>(), 0.20031090049483, 1e-8);
  EXPECT_NEAR(j["state"]["dtheta"].get<double>(), -0.19983247291764, 1e-8);
  EXPECT_NEAR(j["stride_time"].get<double>(), 3.88, 0.01);
  const Json& f = j["floquet"];
  EXPECT_EQ(f["method"], "fd");
  ASSERT_EQ(f["multipliers"].size(), 4u);  // 2 non-trivial + 2 for the dependent phi, dphi
  EXPECT_EQ(f["multipliers"][0].size(), 2u);
  EXPECT_LT(f["max_abs"].get<double>(), 1.0);
  EXPECT_EQ(f["stable"], true);
  ASSERT_EQ(j["events"].size(), 1u);
  EXPECT_EQ(j["events"][0]["name"], "heelstrike");
}

TEST_F(CliTest, FindCycleRimlessWheelClosedFormMultiplier) {
  // Coleman et al. 1997: the return map of the rimless wheel is linear in dtheta^2 with slope
  // cos^2(2 alpha), so the one non-trivial multiplier is cos^2(2 alpha) = 1/2 at alpha = pi/8.
  const Output o =
      Run({"find-cycle", "rimless_wheel", "--set", "slope=0.1", "--floquet", "exact", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = ParseJson(o);
  const Json& mu = j["floquet"]["multipliers"][0];
  EXPECT_NEAR(mu[0].get<double>(), 0.5, 1e-8);
  EXPECT_EQ(mu[1].get<double>(), 0.0);
  EXPECT_EQ(j["floquet"]["method"], "exact");
}

TEST_F(CliTest, FindCycleFlowMultiplierConventions) {
  // The compass gait's section keeps every state free: its trivial multiplier is the stride
  // map's 0 by default and the fixed-period 1 with --fixed-period; the gait's are the same.
  const Output a = Run({"find-cycle", "compass_gait", "--floquet", "exact", "--json"});
  const Output b =
      Run({"find-cycle", "compass_gait", "--floquet", "exact", "--fixed-period", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Json ja = ParseJson(a), jb = ParseJson(b);
  EXPECT_EQ(ja["floquet"]["flow_multiplier"], "stride_map");
  EXPECT_EQ(jb["floquet"]["flow_multiplier"], "fixed_period");
  ASSERT_EQ(ja["floquet"]["kinds"].size(), 4u);
  ASSERT_EQ(jb["floquet"]["kinds"].size(), 4u);
  int flows = 0;
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(ja["floquet"]["kinds"][k], jb["floquet"]["kinds"][k]);
    const double ra = ja["floquet"]["multipliers"][k][0].get<double>();
    const double rb = jb["floquet"]["multipliers"][k][0].get<double>();
    if (ja["floquet"]["kinds"][k] == "flow_direction") {
      ++flows;
      EXPECT_NEAR(ra, 0.0, 1e-8);
      EXPECT_NEAR(rb, 1.0, 1e-8);
    } else {
      EXPECT_NEAR(ra, rb, 1e-9);
    }
  }
  EXPECT_EQ(flows, 1);
  EXPECT_NEAR(ja["floquet"]["max_abs"].get<double>(), jb["floquet"]["max_abs"].get<double>(), 1e-9);
}

TEST_F(CliTest, FindCycleThatFailsExitsThreeWithoutNaN) {
  const Output o = Run({"find-cycle", "simplest_walker", "--set", "slope=0.3", "--json"});
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_THAT(o.out, ::testing::Not(HasSubstr("nan")));
  const Json j = ParseJson(o);
  EXPECT_EQ(j["converged"], false);
  EXPECT_EQ(j["status"], "fell_from_guess");
  EXPECT_TRUE(j["residual"].is_null());
  EXPECT_TRUE(j["floquet"].is_null());
  EXPECT_FALSE(j["message"].get<std::string>().empty());
  const Output table = Run({"find-cycle", "simplest_walker", "--set", "slope=0.3"});
  EXPECT_EQ(table.exit_code, 3);
  EXPECT_THAT(table.out, HasSubstr("no limit cycle (status fell_from_guess)"));
}

// ---------------------------------------------------------------- bad input: exit 2, one line

struct BadInput {
  std::string name;               // test name suffix
  std::vector<std::string> args;  // "{out}" is replaced by a path in an empty scratch directory
  std::string error_regex;
};

void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.name << ":";
  for (const std::string& a : b.args) *os << " " << a;
}

class CliBadInput : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneLineAndNoOutputFile) {
  std::vector<std::string> args;
  for (const std::string& a : GetParam().args) {
    args.push_back(a == "{out}" ? dir_ + "/out.csv" : a);
  }
  const Output o = Run(args);
  EXPECT_EQ(o.exit_code, 2) << o.out << o.err;
  ASSERT_EQ(o.err_lines.size(), 1u) << o.err;
  EXPECT_THAT(o.err_lines[0], ContainsRegex("^hybridgait( [a-z-]+)?: error: "));
  EXPECT_THAT(o.err_lines[0], ContainsRegex(GetParam().error_regex));
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_TRUE(Files().empty());
}

std::vector<BadInput> BadInputs() {
  std::vector<BadInput> cases{

      BadInput{"UnknownModel",
               {"simulate", "no_such_model", "--out", "{out}"},
               "unknown model 'no_such_model'; known: .*simplest_walker"},
      BadInput{"UnknownIntegrator",
               {"simulate", "simplest_walker", "--method", "rk4", "--out", "{out}"},
               "unknown integrator 'rk4' for --method; known: adams, bdf, dopri5"},
      BadInput{"UnknownParameter",
               {"simulate", "simplest_walker", "--set", "slop=0.1", "--out", "{out}"},
               "unknown parameter 'slop' .*for model simplest_walker; known: slope"},
      BadInput{"UnknownState",
               {"simulate", "simplest_walker", "--init", "x=1", "--json"},
               "unknown continuous state or discrete state 'x'.*known: theta, dtheta, phi, dphi"},
      BadInput{"NanValue",
               {"simulate", "simplest_walker", "--set", "slope=nan", "--out", "{out}"},
               "invalid value 'nan' for --set slope: not finite; give a finite"},
      BadInput{"NonNumeric",
               {"simulate", "simplest_walker", "--set", "slope=abc", "--json"},
               "invalid value 'abc' for --set slope: not a number"},
      BadInput{"TrailingGarbage",
               {"simulate", "simplest_walker", "--set", "slope=0.02x"},
               "invalid value '0.02x' for --set slope: not a number"},
      BadInput{
          "NoEquals", {"simulate", "simplest_walker", "--set", "slope"}, "expected NAME=VALUE"},
      BadInput{"InfiniteInit",
               {"simulate", "simplest_walker", "--init", "theta=inf", "--out", "{out}"},
               "'inf' for --init theta: not finite"},
      BadInput{"NegativeStrides",
               {"simulate", "simplest_walker", "--strides", "-1", "--out", "{out}"},
               "invalid value '-1' for --strides: .*at least 1|from 1 to"},
      BadInput{"ZeroStrides", {"simulate", "simplest_walker", "--strides", "0"}, "for --strides"},
      BadInput{"FractionalStrides",
               {"simulate", "simplest_walker", "--strides", "1.5"},
               "'1.5' for --strides"},
      BadInput{"NonNumericStrides",
               {"simulate", "simplest_walker", "--strides", "abc"},
               "'abc' for --strides"},
      BadInput{"NanRtol", {"simulate", "simplest_walker", "--rtol", "nan"}, "'nan' for --rtol"},
      BadInput{"NegativeAtol", {"simulate", "simplest_walker", "--atol", "-1"}, "'-1' for --atol"},
      BadInput{"ZeroTMax", {"simulate", "simplest_walker", "--t-max", "0"}, "'0' for --t-max"},
      BadInput{"ZeroMaxEvents",
               {"simulate", "simplest_walker", "--max-events", "0"},
               "'0' for --max-events"},
      BadInput{"NegativeOutputInterval",
               {"simulate", "simplest_walker", "--out", "{out}", "--output-interval", "-1"},
               "'-1' for --output-interval"},
      BadInput{"OutputIntervalWithoutOut",
               {"simulate", "simplest_walker", "--output-interval", "0.1"},
               "--output-interval requires --out"},
      BadInput{"UnknownOption",
               {"simulate", "simplest_walker", "--bogus", "--out", "{out}"},
               "not expected: --bogus; run 'hybridgait simulate --help'"},
      BadInput{"MissingOutDirectory",
               {"simulate", "simplest_walker", "--out", "/nonexistent_dir_hybridgait/x.csv"},
               "directory '/nonexistent_dir_hybridgait' does not exist; create it"},
      BadInput{"MissingModel", {"simulate", "--json"}, "MODEL is required"},
      BadInput{"UnknownSubcommand",
               {"simulat", "simplest_walker"},
               "unknown subcommand 'simulat'; known: .*simulate"},
      BadInput{"NoSubcommand", {}, "A subcommand is required"},
      BadInput{"UnknownOptionBeforeSubcommand", {"--bogus"}, "unknown option '--bogus'"}};
  const std::vector<BadInput> find_cycle{
      BadInput{"FindCycleUnknownFloquet",
               {"find-cycle", "simplest_walker", "--floquet", "x"},
               "unknown Floquet method 'x' for --floquet; known: fd, exact, none"},
      BadInput{"FindCycleTrailingEmptyFree", {"find-cycle", "simplest_walker", "--free", "theta,"},
               "--free 'theta,' has an empty name; give comma-separated names, e.g. --free theta$"},
      BadInput{"FindCycleUnknownFree",
               {"find-cycle", "simplest_walker", "--free", "theta,q"},
               "unknown continuous state 'q' for model simplest_walker; known: theta"},
      BadInput{"FindCycleDependentFree",
               {"find-cycle", "simplest_walker", "--free", "phi"},
               "'phi' .*cannot be free"},
      BadInput{"FindCycleNanSet",
               {"find-cycle", "simplest_walker", "--set", "slope=nan"},
               "'nan' for --set slope: not finite"},
      BadInput{"FindCycleBadIterations",
               {"find-cycle", "simplest_walker", "--max-iterations", "1e3"},
               "'1e3' for --max-iterations: not an integer"},
      BadInput{"FindCycleUnknownShooting",
               {"find-cycle", "simplest_walker", "--shooting", "double"},
               "unknown shooting 'double' for --shooting; known: single, multiple"},
      BadInput{"FindCycleZeroSegments",
               {"find-cycle", "simplest_walker", "--shooting", "multiple", "--segments", "0"},
               "invalid value '0' for --segments: out of range; must be an integer from 1 to 1000"},
      BadInput{"FindCycleSegmentsWithSingleShooting",
               {"find-cycle", "simplest_walker", "--segments", "2"},
               "--segments needs --shooting multiple"},
      BadInput{"FindCycleSegmentsNotDividingStrides",
               {"find-cycle", "simplest_walker", "--shooting", "multiple", "--segments", "2"},
               "2 segments do not divide the 1 strides of the map"},
      BadInput{"FindCycleMultipleShootingFreeSubset",
               {"find-cycle", "simplest_walker", "--shooting", "multiple", "--free", "theta"},
               "not free: dtheta; make every section coordinate free"},
      BadInput{"ContinueSegmentsWithSingleShooting",
               {"continue", "simplest_walker", "--param", "slope", "--to", "0.01", "--segments",
                "2"},
               "--segments needs --shooting multiple"},
      BadInput{"ContinueSegmentsNotDividingStrides",
               {"continue", "simplest_walker", "--param", "slope", "--to", "0.01", "--strides", "3",
                "--shooting", "multiple", "--segments", "2"},
               "2 segments do not divide the 3 strides of the map"},
      BadInput{"OptimizeMultipleShootingWithConstraints",
               {"optimize", "simplest_walker", "--objective", "speed", "--vary", "slope",
                "--algorithm", "slsqp", "--shooting", "multiple"},
               "multiple shooting is for the inner cycle search.*use periodicity inner"}};
  cases.insert(cases.end(), find_cycle.begin(), find_cycle.end());
  const std::vector<std::string> opt = {"optimize", "bounding_quadruped"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> v = opt;
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  const std::vector<BadInput> optimize{
      BadInput{"OptimizeUnknownObjective", with({"--objective", "COTT", "--vary", "kl"}),
               "unknown stride output 'COTT' of model bounding_quadruped; known: stride_time, "
               "step_length, speed, positive_work, COT"},
      BadInput{"OptimizeUnknownParameter", with({"--vary", "kl,sinalphaF_11"}),
               "unknown parameter 'sinalphaF_11'"},
      BadInput{"OptimizeNoVary", with({}), "--vary is required"},
      BadInput{"OptimizeEmptyVary", with({"--vary", ","}), "--vary ',' has an empty name"},
      BadInput{"OptimizeInvertedBounds", with({"--vary", "kl", "--bounds", "kl=12:8"}),
               "LO must be below HI"},
      BadInput{"OptimizeNanBounds", with({"--vary", "kl", "--bounds", "kl=nan:8"}),
               "not finite"},
      BadInput{"OptimizeBadBoundsSyntax", with({"--vary", "kl", "--bounds", "kl:8"}),
               "give NAME=LO:HI"},
      BadInput{"OptimizeBoundsOutsideDomain", with({"--vary", "m3", "--bounds", "m3=-1:1"}),
               "out of range"},
      BadInput{"OptimizeUnknownAlgorithm", with({"--vary", "kl", "--algorithm", "newton"}),
               "unknown optimization algorithm 'newton' for --algorithm; known: bobyqa, cobyla, "
               "neldermead, sbplx, slsqp, auglag, mma, ccsaq, lbfgs, bfgs"},
      BadInput{"OptimizeZeroStarts", with({"--vary", "kl", "--starts", "0"}), "'0' for --starts"},
      BadInput{"OptimizeNonIntegerSeed", with({"--vary", "kl", "--seed", "1.5"}),
               "'1.5' for --seed: not an integer"},
      BadInput{"OptimizeUnknownPeriodicity", with({"--vary", "kl", "--periodicity", "outer"}),
               "known: inner, constraints"},
      BadInput{"OptimizeConstraintsWithMma",
               with({"--vary", "kl", "--algorithm", "mma", "--periodicity", "constraints"}),
               "needs algorithm slsqp or auglag"},
      BadInput{"OptimizeCheckGradientsWithoutGradients",
               with({"--vary", "kl", "--check-gradients"}), "needs a gradient algorithm"},
      BadInput{"OptimizeBadMaxEvals", with({"--vary", "kl", "--max-evals", "0"}),
               "--max-evals"},
      // Found as a new user would: each of these was accepted, or worded by the parser library.
      BadInput{"OptimizeTrailingEmptyName", with({"--vary", "hip_offset,"}),
               "--vary 'hip_offset,' has an empty name; give comma-separated names, e.g. "
               "--vary hip_offset$"},
      BadInput{"OptimizeRepeatedBounds",
               with({"--vary", "kl", "--bounds", "kl=8:12", "--bounds", "kl=9:11"}),
               "--bounds is given twice for 'kl'; give one --bounds per parameter"},
      BadInput{"OptimizeEmptyBounds", with({"--vary", "hip_offset", "--bounds", "hip_offset=0.01:0.01"}),
               "LO must be below HI; give e.g. --bounds hip_offset=0.01:0.11$"},
      BadInput{"DiscreteStateOutOfRange",
               {"simulate", "bounding_quadruped", "--init", "phaseF=3", "--out", "{out}"},
               "discrete state 'phaseF' = 3 is out of range \\[1, 2\\] for model "
               "bounding_quadruped; set e.g. --init phaseF=2 \\(the default\\)"},
      BadInput{"ContinueTargetOutsideTheParameterRange",
               {"continue", "simplest_walker", "--param", "slope", "--to", "2"},
               "--to 2 is outside the range .* of parameter 'slope' of model simplest_walker; "
               "give a value inside it"},
      BadInput{"InitWithoutValueSuggestsItsName", {"simulate", "simplest_walker", "--init", "theta"},
               "expected NAME=VALUE, for example --init theta=0.1$"},
      BadInput{"OptionGivenTwice",
               {"simulate", "simplest_walker", "--out", "{out}", "--out", "{out}"},
               "--out takes one value, got 2; give it once"},
      BadInput{"MultibyteCharacterQuotedWhole", {"simulate", "simplest_walker", "--set", "slope=0.02\u00e9"},
               "unexpected '\u00e9' after '0.02'"}};
  cases.insert(cases.end(), optimize.begin(), optimize.end());
  return cases;
}

TEST_F(CliTest, OptimizeWithoutAStartGaitExitsThreeWithTheReason) {
  // At three times the stride frequency the legs are still on the ground when the period ends.
  const Output o = Run({"optimize", "bounding_quadruped", "--vary", "sinalphaF_1", "--set",
                        "strideFreq=3", "--max-evals", "2", "--json"});
  EXPECT_EQ(o.exit_code, 3) << o.err;
  const Json j = ParseJson(o);
  EXPECT_EQ(j["status"], "no_start_gait");
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr("no limit cycle at the start"));
}

// A run that does not lower the objective (one evaluation stays at the start) is not an
// optimum: status not_improved, exit 3. The gradient check is a report: exit 0 with its entry.
TEST_F(CliTest, OptimizeThatDoesNotImproveExitsThreeAndTheGradientCheckReports) {
  const std::vector<std::string> biped = {"optimize", "actuated_biped", "--vary",
                                          "hip_offset,coship_1", "--bounds", "hip_offset=0.008:0.016",
                                          "--bounds", "coship_1=-0.01:0.016", "--json", "-q"};
  std::vector<std::string> args = biped;
  args.insert(args.end(), {"--algorithm", "slsqp", "--max-evals", "1"});
  Output o = Run(args);
  EXPECT_EQ(o.exit_code, 3) << o.err;
  Json j = ParseJson(o);
  EXPECT_EQ(j["status"], "not_improved");
  EXPECT_EQ(j["starts"].size(), 1u);
  args = biped;
  args.insert(args.end(), {"--algorithm", "mma", "--check-gradients"});
  o = Run(args);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  j = ParseJson(o);
  EXPECT_EQ(j["status"], "gradients_checked");
  EXPECT_LT(j["gradient_check"]["error"].get<double>(), 1e-4);
  EXPECT_EQ(j["gradient_check"]["entries"], 2);
}

TEST_F(CliTest, OptimizeLowersCostOfTransportAndPrintsTheDesignDocument) {
  const Output o = Run({"optimize", "bounding_quadruped", "--vary", "sinalphaF_1",
                        "--max-evals", "6", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = ParseJson(o);
  for (const char* key : {"objective", "start_objective", "final_objective", "parameters",
                          "periodicity_residual", "cycle", "evaluations", "nlopt_result",
                          "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LT(j["final_objective"].get<double>(), j["start_objective"].get<double>());
  EXPECT_LE(j["periodicity_residual"].get<double>(), 1e-9);
  EXPECT_TRUE(j["cycle"]["converged"].get<bool>());
  EXPECT_TRUE(j["cycle"]["outputs"].contains("COT"));
  // Progress on stderr, one line per evaluation.
  EXPECT_THAT(o.err, HasSubstr("optimize: eval    1  COT"));
}

INSTANTIATE_TEST_SUITE_P(Cases, CliBadInput, ::testing::ValuesIn(BadInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& param_info) {
                           return param_info.param.name;
                         });

}  // namespace
