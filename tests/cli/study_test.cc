// Study files: ParseStudy on good and bad input (every class of error, named by file, line and
// key), a seeded fuzz of the parser, every file in studies/, and `hybridgait study` end to end
// through the real binary: files, summary.json, agreement with the single subcommands, exit codes.
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_report.h"
#include "hybridgait/study/study_run.h"

#include <dirent.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "run_command.h"

namespace hybridgait {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using Json = nlohmann::json;

// ------------------------------------------------------------------------------ parsing

const char* const kFullStudy = R"(
name = "full"
description = "every key"
model = "simplest_walker"
raw_init = true

[set]
slope = 0.004

[init]
theta = 0.2
dtheta = -0.2

[integrator]
rtol = 1e-9
atol = 1e-11
t_max = 20
method = "dopri5"

[[jobs]]
kind = "simulate"
name = "walk"
strides = 3
max_events = 100
output_interval = 0.05

[[jobs]]
kind = "find_cycle"
start = "walk"
free = ["theta", "dtheta"]
periodic = ["theta", "dtheta"]
floquet = "exact"
fixed_period = true
strides = 2
max_iterations = 30
residual_tolerance = 1e-11

[[jobs]]
kind = "continue"
param = "slope"
to = 0.01
from = 0.005
step = 0.001
max_step = 0.002
max_points = 7
plot_y = "speed"

[[jobs]]
kind = "find_cycle"
)";

TEST(ParseStudy, ReadsEveryKey) {
  const Study s = ParseStudy(kFullStudy, "dir/full.toml", &BuiltinModels());
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.description, "every key");
  EXPECT_EQ(s.model, "simplest_walker");
  EXPECT_TRUE(s.raw_init);
  ASSERT_EQ(s.set.size(), 1u);
  EXPECT_EQ(s.set[0].first, "slope");
  EXPECT_EQ(s.set[0].second, 0.004);
  ASSERT_EQ(s.init.size(), 2u);
  EXPECT_EQ(s.integrator.rtol, 1e-9);
  EXPECT_EQ(s.integrator.atol, 1e-11);
  EXPECT_EQ(s.integrator.t_max, 20.0);  // a TOML integer is a number too
  EXPECT_EQ(s.integrator.method, IntegratorMethod::kDopri5);
  ASSERT_EQ(s.jobs.size(), 4u);
  const StudyJob& sim = s.jobs[0];
  EXPECT_EQ(sim.kind, StudyJobKind::kSimulate);
  EXPECT_EQ(sim.name, "walk");
  EXPECT_EQ(sim.As<SimulateJob>().strides, 3);
  EXPECT_EQ(sim.As<SimulateJob>().max_events, 100);
  EXPECT_EQ(sim.As<SimulateJob>().output_interval, 0.05);
  const StudyJob& cyc = s.jobs[1];
  EXPECT_EQ(cyc.kind, StudyJobKind::kFindCycle);
  EXPECT_EQ(cyc.name, "find_cycle");  // default: the kind
  EXPECT_EQ(cyc.start, "walk");
  const FindCycleJob& cycle = cyc.As<FindCycleJob>();
  EXPECT_EQ(cycle.free, (std::vector<std::string>{"theta", "dtheta"}));
  EXPECT_EQ(cycle.floquet, FloquetChoice::kExact);
  EXPECT_TRUE(cycle.fixed_period);
  EXPECT_FALSE(s.jobs[3].As<FindCycleJob>().fixed_period);  // default
  EXPECT_EQ(cycle.strides, 2);
  EXPECT_EQ(cycle.max_iterations, 30);
  EXPECT_EQ(cycle.residual_tolerance, 1e-11);
  const StudyJob& con = s.jobs[2];
  EXPECT_EQ(con.kind, StudyJobKind::kContinue);
  const ContinueJob& branch = con.As<ContinueJob>();
  EXPECT_EQ(branch.param, "slope");
  EXPECT_EQ(branch.to, 0.01);
  EXPECT_EQ(branch.from, 0.005);
  EXPECT_EQ(branch.step, 0.001);
  EXPECT_EQ(branch.max_step, 0.002);
  EXPECT_EQ(branch.max_points, 7);
  EXPECT_EQ(branch.plot_y, "speed");
  // Where each value was given, for the job layer's range messages.
  ASSERT_NE(branch.places.Find("max_points"), nullptr);
  EXPECT_THAT(*branch.places.Find("max_points"), ContainsRegex("^dir/full\\.toml:[0-9]+: jobs\\[2\\]\\.max_points$"));
  EXPECT_EQ(s.jobs[3].name, "find_cycle_2");  // the kind repeats
  EXPECT_THAT(con.where, HasSubstr("dir/full.toml:"));
  EXPECT_THAT(con.where, HasSubstr("jobs[2]"));
}

TEST(ParseStudy, DefaultsAndNameFromFile) {
  const Study s = ParseStudy("model = \"rimless_wheel\"\n[[jobs]]\nkind = \"find_cycle\"\n",
                             "some/where/my wheel.toml");
  EXPECT_EQ(s.name, "my_wheel");
  EXPECT_FALSE(s.raw_init);
  EXPECT_TRUE(s.set.empty());
  EXPECT_FALSE(s.integrator.rtol.has_value());
  ASSERT_EQ(s.jobs.size(), 1u);
  EXPECT_FALSE(s.jobs[0].As<FindCycleJob>().strides.has_value());
  EXPECT_FALSE(s.jobs[0].As<FindCycleJob>().floquet.has_value());  // the layer's default
}

TEST(ParseStudy, ReadsPerJobTablesAndBranchStarts) {
  const Study s = ParseStudy(R"(
model = "simplest_walker"
[set]
slope = 0.009
[init]
theta = 0.2
[integrator]
rtol = 1e-9
method = "adams"
[[jobs]]
kind = "continue"
name = "b"
param = "slope"
to = 0.01
[[jobs]]
kind = "simulate"
start = "b"
start_point = -1
[jobs.set]
slope = 0.0095
[jobs.integrator]
method = "dopri5"
[[jobs]]
kind = "find_cycle"
start = "b"
start_near = 0.0093
[[jobs]]
kind = "simulate"
init = {theta = 0.21, dtheta = -0.2}
)", "per_job.toml", &BuiltinModels());
  ASSERT_EQ(s.jobs.size(), 4u);
  EXPECT_EQ(s.jobs[1].start_point, -1);
  EXPECT_FALSE(s.jobs[1].start_near.has_value());
  EXPECT_EQ(s.jobs[2].start_near, 0.0093);
  EXPECT_FALSE(s.jobs[2].start_point.has_value());
  using Values = std::vector<std::pair<std::string, double>>;
  EXPECT_EQ(JobSet(s, s.jobs[1]), (Values{{"slope", 0.0095}}));
  EXPECT_EQ(JobSet(s, s.jobs[2]), (Values{{"slope", 0.009}}));  // the study's
  EXPECT_EQ(JobInit(s, s.jobs[3]), (Values{{"theta", 0.21}, {"dtheta", -0.2}}));
  EXPECT_EQ(JobInit(s, s.jobs[0]), (Values{{"theta", 0.2}}));
  const StudyIntegrator own = JobIntegrator(s, s.jobs[1]);
  EXPECT_EQ(own.method, IntegratorMethod::kDopri5);
  EXPECT_EQ(own.rtol, 1e-9);  // not overridden: the study's
  EXPECT_EQ(JobIntegrator(s, s.jobs[2]).method, IntegratorMethod::kAdams);
  EXPECT_TRUE(s.jobs[0].set.empty());
}

struct BadStudy {
  std::string label;
  std::string text;
  std::string message_regex;  // in the one-line message
  bool unknown_name = false;  // UnknownName rather than plain InvalidArgument
};

void PrintTo(const BadStudy& b, std::ostream* os) { *os << b.label; }

class ParseStudyBad : public ::testing::TestWithParam<BadStudy> {};

// Read and checked (CheckStudy resolves every job, which checks the values' ranges).
TEST_P(ParseStudyBad, ThrowsOneLineNamingFileKeyAndFix) {
  const BadStudy& b = GetParam();
  try {
    CheckStudy(ParseStudy(b.text, "bad.toml", &BuiltinModels()), BuiltinModels());
    FAIL() << "no error for " << b.label;
  } catch (const UnknownName& e) {
    EXPECT_TRUE(b.unknown_name) << e.what();
    EXPECT_THAT(e.what(), ContainsRegex(b.message_regex));
    EXPECT_THAT(e.what(), ContainsRegex("^bad\\.toml"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  } catch (const InvalidArgument& e) {
    EXPECT_FALSE(b.unknown_name) << e.what();
    EXPECT_THAT(e.what(), ContainsRegex(b.message_regex));
    EXPECT_THAT(e.what(), ContainsRegex("^bad\\.toml"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

std::string Job(const std::string& body) {
  return "model = \"simplest_walker\"\n[[jobs]]\n" + body + "\n";
}

std::string Quadruped(const std::string& body) {
  return "model = \"bounding_quadruped\"\n[[jobs]]\n" + body + "\n";
}

// An optimal_gaits job of the actuated biped with `along` (and `extra` keys).
std::string Gaits(const std::string& along, const std::string& extra = "") {
  return "model = \"actuated_biped\"\n[[jobs]]\nkind = \"optimal_gaits\"\n"
         "vary = [\"hip_offset\", \"coship_1\"]\n" + extra + "along = " + along + "\n";
}

std::string CompassCurve(const std::string& body) {
  return "model = \"compass_gait\"\n[[jobs]]\nkind = \"bifurcation_curve\"\n" + body + "\n";
}

const char kJunk[] = "\x7f" "ELF\x02\x01\x00\xff\xfe\x00junk";

std::vector<BadStudy> BadStudies() {
  const std::string ok = "\n[[jobs]]\nkind = \"find_cycle\"\n";
  return {
      {"empty", "", "bad\\.toml: model: missing; add model = "},
      {"binary", std::string(kJunk, sizeof kJunk - 1), "not a valid TOML file"},
      {"syntax", "model = \"simplest_walker\"\nslope = = 3\n", "bad\\.toml:2: not a valid TOML"},
      {"unterminated", "model = \"simplest_walker\n", "not a valid TOML file"},
      {"duplicate key", "model = \"a\"\nmodel = \"b\"\n", "bad\\.toml:2: not a valid TOML"},
      {"no jobs", "model = \"simplest_walker\"\n", "jobs: the study has no jobs"},
      {"jobs not array", "model = \"simplest_walker\"\njobs = 3\n",
       ":2: jobs: must be an array of tables, got an integer"},
      {"job not table", "model = \"simplest_walker\"\njobs = [1]\n", "jobs\\[0\\]: must be a table"},
      {"unknown top key", "model = \"simplest_walker\"\nslop = 0.1\n" + ok,
       "bad\\.toml:2: slop: unknown key 'slop'.*known keys here: name", true},
      {"unknown integrator key", "model = \"simplest_walker\"\n[integrator]\nrtoll = 1e-9\n" + ok,
       ":3: integrator.rtoll: unknown key", true},
      {"unknown job key", Job("kind = \"simulate\"\nfree = [\"theta\"]"),
       ":4: jobs\\[0\\].free: unknown key 'free' for a simulate job", true},
      {"missing kind", Job("name = \"x\""), "jobs\\[0\\]: has no kind"},
      {"unknown kind", Job("kind = \"optimise\""), ":3: jobs\\[0\\].kind: unknown job kind",
       true},
      {"kind wrong type", Job("kind = 3"), "jobs\\[0\\].kind: must be a string, got an integer"},
      {"model wrong type", "model = 1\n" + ok, ":1: model: must be a string, got an integer"},
      {"unknown model", "model = \"simplest_walkr\"\n" + ok,
       ":1: model: unknown model 'simplest_walkr'; known: .*simplest_walker", true},
      {"set not table", "model = \"simplest_walker\"\nset = 1\n" + ok, "set: must be a table"},
      {"set wrong type", "model = \"simplest_walker\"\n[set]\nslope = \"0.01\"\n" + ok,
       ":3: set.slope: must be a number, got a string"},
      {"set bool", "model = \"simplest_walker\"\n[set]\nslope = true\n" + ok,
       "set.slope: must be a number, got a boolean"},
      {"set inf", "model = \"simplest_walker\"\n[set]\nslope = inf\n" + ok,
       "set.slope: must be a finite number"},
      {"set nan", "model = \"simplest_walker\"\n[set]\nslope = nan\n" + ok,
       "set.slope: must be a finite number"},
      {"unknown parameter", "model = \"simplest_walker\"\n[set]\nslop = 0.01\n" + ok,
       ":3: set.slop: unknown parameter 'slop' of model simplest_walker; known: slope", true},
      {"unknown state", "model = \"simplest_walker\"\n[init]\ntheta0 = 0.1\n" + ok,
       ":3: init.theta0: unknown state 'theta0'.*known: theta, dtheta, phi, dphi", true},
      {"raw_init wrong type", "model = \"simplest_walker\"\nraw_init = 1\n" + ok,
       "raw_init: must be a boolean"},
      {"rtol out of range", "model = \"simplest_walker\"\n[integrator]\nrtol = 2\n" + ok,
       ":3: integrator.rtol: must lie in \\[1e-14, 0.001\\], got 2"},
      {"rtol too small", "model = \"simplest_walker\"\n[integrator]\nrtol = 1e-30\n" + ok,
       ":3: integrator.rtol: must lie in \\[1e-14, 0.001\\], got 1e-30"},
      {"atol negative", "model = \"simplest_walker\"\n[integrator]\natol = -1\n" + ok,
       "integrator.atol: must lie in \\[1e-20, 0.001\\]"},
      {"t_max too large", "model = \"simplest_walker\"\n[integrator]\nt_max = 1e100\n" + ok,
       "integrator.t_max: must be positive and at most 1e\\+06"},
      {"unknown method", "model = \"simplest_walker\"\n[integrator]\nmethod = \"rk4\"\n" + ok,
       "integrator.method: unknown integrator 'rk4'; known: adams, bdf, dopri5", true},
      {"strides zero", Job("kind = \"simulate\"\nstrides = 0"),
       ":4: jobs\\[0\\].strides: must be an integer from 1 to 1000000, got 0"},
      {"strides float", Job("kind = \"simulate\"\nstrides = 4.5"),
       "jobs\\[0\\].strides: must be an integer, got a float"},
      {"strides string", Job("kind = \"simulate\"\nstrides = \"40\""),
       "jobs\\[0\\].strides: must be an integer, got a string"},
      {"output_interval zero", Job("kind = \"simulate\"\noutput_interval = 0"),
       "output_interval: must be positive"},
      {"fixed_period wrong type", Job("kind = \"find_cycle\"\nfixed_period = \"yes\""),
       ":4: jobs\\[0\\].fixed_period: must be a boolean, got a string; write true or false"},
      {"free not array", Job("kind = \"find_cycle\"\nfree = \"theta\""),
       "jobs\\[0\\].free: must be an array of names, got a string"},
      {"free element", Job("kind = \"find_cycle\"\nfree = [\"theta\", 2]"),
       "jobs\\[0\\].free\\[1\\]: must be a name"},
      {"free twice", Job("kind = \"find_cycle\"\nfree = [\"theta\", \"theta\"]"),
       ":4: jobs\\[0\\].free\\[1\\]: state 'theta' is named twice"},
      {"free empty", Job("kind = \"find_cycle\"\nfree = []"), "must name at least one state"},
      {"unknown free", Job("kind = \"find_cycle\"\nfree = [\"theta\", \"omega\"]"),
       ":4: jobs\\[0\\].free: unknown continuous state 'omega'", true},
      {"unknown periodic", Job("kind = \"find_cycle\"\nperiodic = [\"x\"]"),
       "jobs\\[0\\].periodic: unknown continuous state 'x'", true},
      {"unknown floquet", Job("kind = \"find_cycle\"\nfloquet = \"fast\""),
       "jobs\\[0\\].floquet: unknown Floquet method 'fast'; known: fd, exact, none", true},
      {"cycle strides range", Job("kind = \"find_cycle\"\nstrides = 1001"),
       "must be an integer from 1 to 1000, got 1001"},
      {"residual_tolerance", Job("kind = \"find_cycle\"\nresidual_tolerance = -1e-10"),
       "residual_tolerance: must be positive"},
      {"residual_tolerance too loose", Job("kind = \"find_cycle\"\nresidual_tolerance = 1"),
       "residual_tolerance: must be positive and at most 0.0001, got 1"},
      {"continue without param", Job("kind = \"continue\"\nto = 0.01"),
       "a continue job needs param"},
      {"continue without to", Job("kind = \"continue\"\nparam = \"slope\""),
       "a continue job needs to"},
      {"to wrong type", Job("kind = \"continue\"\nparam = \"slope\"\nto = \"x\""),
       ":5: jobs\\[0\\].to: must be a number, got a string"},
      {"unknown param", Job("kind = \"continue\"\nparam = \"slop\"\nto = 0.01"),
       ":4: jobs\\[0\\].param: unknown parameter 'slop'", true},
      {"from equals to", Job("kind = \"continue\"\nparam = \"slope\"\nto = 0.01\nfrom = 0.01"),
       "from and to are both 0.01"},
      {"empty plot_y", Job("kind = \"continue\"\nparam = \"slope\"\nto = 0.01\nplot_y = \"\""),
       ":6: jobs\\[0\\].plot_y: must not be empty"},
      {"unknown plot_y", Job("kind = \"continue\"\nparam = \"slope\"\nto = 0.01\nplot_y = \"v\""),
       ":6: jobs\\[0\\].plot_y: unknown plot quantity 'v'.*known: stride_time, step_length, speed, theta", true},
      {"negative step", Job("kind = \"continue\"\nparam = \"slope\"\nto = 0.01\nstep = -1"),
       "jobs\\[0\\].step: must be positive"},
      {"max_points", Job("kind = \"continue\"\nparam = \"slope\"\nto = 0.01\nmax_points = 1"),
       "max_points: must be an integer from 2 to 1000000"},
      {"curve without type", CompassCurve("param = \"mh\"\nto = 11\nwith = \"slope\""),
       "jobs\\[0\\]: a bifurcation_curve job needs type; add e.g. type = \"period_doubling\""},
      {"curve without with", CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11"),
       "a bifurcation_curve job needs with"},
      {"unknown curve type", CompassCurve("type = \"flip\"\nparam = \"mh\"\nto = 11\nwith = \"slope\""),
       ":4: jobs\\[0\\].type: unknown curve type 'flip'; known: fold, period_doubling, "
       "neimark_sacker", true},
      {"curve with its own parameter",
       CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11\nwith = \"mh\""),
       ":7: jobs\\[0\\].with: names the continued parameter 'mh' again"},
      {"curve unknown with", CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11\nwith = \"slop\""),
       ":7: jobs\\[0\\].with: unknown parameter 'slop'", true},
      {"curve to at its start",
       CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 10\nwith = \"slope\""),
       "jobs\\[0\\].*--to mh = 10 is the start value"},
      {"curve near wrong type",
       CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11\nwith = \"slope\"\nnear = \"x\""),
       ":8: jobs\\[0\\].near: must be a number, got a string"},
      {"curve max_points",
       CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11\nwith = \"slope\"\nmax_points = 1"),
       "max_points: must be an integer from 2 to 1000000"},
      {"curve unknown key",
       CompassCurve("type = \"fold\"\nparam = \"mh\"\nto = 11\nwith = \"slope\"\nfrom = 1"),
       ":8: jobs\\[0\\].from: unknown key 'from' for a bifurcation_curve job", true},
      {"bad job name", Job("kind = \"simulate\"\nname = \"../x\""), "invalid job name '../x'"},
      {"summary job name", Job("kind = \"simulate\"\nname = \"summary\""),
       "invalid job name 'summary'"},
      {"duplicate job name",
       Job("kind = \"simulate\"\nname = \"a\"\n[[jobs]]\nkind = \"simulate\"\nname = \"a\""),
       ":7: jobs\\[1\\].name: job name 'a' is already used"},
      {"start unknown", Job("kind = \"find_cycle\"\nstart = \"walk\""),
       ":4: jobs\\[0\\].start: 'walk' is not an earlier job; .*there is none before", true},
      {"start later job",
       Job("kind = \"find_cycle\"\nstart = \"walk\"\n[[jobs]]\nkind = \"simulate\"\nname = "
           "\"walk\""),
       "'walk' is not an earlier job", true},
      {"bad study name", "name = \"a b\"\nmodel = \"simplest_walker\"\n" + ok,
       ":1: name: invalid study name 'a b'"},
      // optimize jobs: the keys of `hybridgait optimize`, typed and ranged by the same schema.
      {"optimize without vary", Quadruped("kind = \"optimize\""), "an optimize job needs vary"},
      {"optimize vary empty", Quadruped("kind = \"optimize\"\nvary = []"),
       "jobs\\[0\\].vary: must name at least one parameter; write e.g. vary = \\[\"sinalphaF_1\"\\]$"},
      {"optimize vary twice", Quadruped("kind = \"optimize\"\nvary = [\"kl\", \"kl\"]"),
       "parameter 'kl' is named twice"},
      {"optimize unknown vary", Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_11\"]"),
       ":4: jobs\\[0\\].vary: unknown parameter 'sinalphaF_11' of model bounding_quadruped", true},
      {"optimize unknown objective",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nobjective = \"COTT\""),
       ":5: jobs\\[0\\].objective: unknown stride output 'COTT'.*known: stride_time, .*COT", true},
      {"optimize bounds not pair",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nbounds = { sinalphaF_1 = 0.3 }"),
       "jobs\\[0\\].bounds.sinalphaF_1: must be \\[LO, HI\\]"},
      {"optimize bounds inverted",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nbounds = { sinalphaF_1 = [0.3, 0.1] }"),
       "bounds.sinalphaF_1: LO must be below HI, got \\[0.3, 0.1\\]"},
      {"optimize bounds not finite",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nbounds = { sinalphaF_1 = [0, inf] }"),
       "bounds.sinalphaF_1\\[1\\]: must be a finite number"},
      {"optimize bounds not varied",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nbounds = { kl = [1, 20] }"),
       "bounds.kl: 'kl' is not varied", true},
      {"optimize unknown algorithm",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nalgorithm = \"newton\""),
       "jobs\\[0\\].algorithm: unknown optimization algorithm 'newton'; known: bobyqa, cobyla", true},
      {"optimize max_evals zero",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nmax_evals = 0"),
       ":5: jobs\\[0\\].max_evals: must be an integer from 1 to 100000, got 0; write e.g. "
       "max_evals = 200"},
      {"optimize max_evals float",
       Quadruped("kind = \"optimize\"\nvary = [\"sinalphaF_1\"]\nmax_evals = 2.0"),
       "max_evals: must be an integer, got a float"},
      {"optimize unknown key", Quadruped("kind = \"optimize\"\nvary = [\"kl\"]\nmax_eval = 3"),
       "jobs\\[0\\].max_eval: unknown key 'max_eval' for an optimize job", true},
      // Grid jobs: keys, types, grids, limits, basin coordinates.
      {"sweep unknown key", Job("kind = \"sweep\"\nx = {param = \"slope\", values = [0.01]}\nthreads = 2"),
       ":5: jobs\\[0\\].threads: unknown key 'threads' for a sweep job", true},
      {"sweep no x", Job("kind = \"sweep\""), "jobs\\[0\\]: a sweep job needs x"},
      {"sweep axis unknown key",
       Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.01, to = 0.02, num = 3}"),
       ":4: jobs\\[0\\].x.num: unknown key 'num'", true},
      {"sweep axis wrong type", Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.01, to = 0.02, n = 2.5}"),
       ":4: jobs\\[0\\].x.n: must be an integer, got a float"},
      {"sweep axis not a table", Job("kind = \"sweep\"\nx = \"slope\""), ":4: jobs\\[0\\].x: must be a table"},
      {"sweep empty list", Job("kind = \"sweep\"\nx = {param = \"slope\", values = []}"),
       ":4: jobs\\[0\\].x.values: is empty"},
      {"sweep inverted", Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.02, to = 0.01, n = 3}"),
       ":4: jobs\\[0\\].x.to: the range \\[0.02, 0.01\\] is inverted"},
      {"sweep empty range", Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.02, to = 0.02, n = 3}"),
       "jobs\\[0\\].x.to: the range \\[0.02, 0.02\\] is empty"},
      {"sweep too large",
       Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.001, to = 0.02, n = 1000}\n"
           "y = {param = \"g\", from = 1, to = 2, n = 1000}"),
       "jobs\\[0\\]: the grid has 1000000 points, more than max_points = 100000"},
      {"sweep over stated limit",
       Job("kind = \"sweep\"\nx = {param = \"slope\", from = 0.001, to = 0.02, n = 20}\nmax_points = 10"),
       ":5: jobs\\[0\\].max_points: the grid has 20 points, more than max_points = 10"},
      {"sweep log through zero",
       Job("kind = \"sweep\"\nx = {param = \"slope\", from = -0.01, to = 0.02, n = 3, spacing = \"log\"}"),
       "jobs\\[0\\].x.spacing: log spacing needs from and to of one sign"},
      {"sweep unknown parameter", Job("kind = \"sweep\"\nx = {param = \"slop\", values = [0.01]}"),
       ":4: jobs\\[0\\].x.param: unknown parameter 'slop'", true},
      {"sweep same parameter twice",
       Job("kind = \"sweep\"\nx = {param = \"slope\", values = [0.01]}\ny = {param = \"slope\", values = [0.02]}"),
       ":5: jobs\\[0\\].y: x and y both vary 'slope'"},
      {"basin without start",
       Job("kind = \"basin\"\nx = {state = \"theta\", from = 0.1, to = 0.2, n = 3}\n"
           "y = {state = \"dtheta\", from = -0.3, to = -0.1, n = 3}"),
       "start must name an earlier find_cycle or optimize job"},
      {"basin not a state",
       Job("kind = \"find_cycle\"\nname = \"c\"\n[[jobs]]\nkind = \"basin\"\nstart = \"c\"\n"
           "x = {state = \"thet\", from = 0.1, to = 0.2, n = 3}\ny = {state = \"dtheta\", from = -0.3, to = -0.1, n = 3}"),
       ":8: jobs\\[1\\].x.state: unknown continuous state 'thet'", true},
      {"basin dependent coordinate",
       Job("kind = \"find_cycle\"\nname = \"c\"\n[[jobs]]\nkind = \"basin\"\nstart = \"c\"\n"
           "x = {state = \"theta\", from = 0.1, to = 0.2, n = 3}\ny = {state = \"phi\", from = 0.3, to = 0.4, n = 3}"),
       ":9: jobs\\[1\\].y.state: 'phi' is not a coordinate of the section of simplest_walker \\(it is dependent\\)"},
      {"basin one value", Job("kind = \"find_cycle\"\nname = \"c\"\n[[jobs]]\nkind = \"basin\"\nstart = \"c\"\n"
           "x = {state = \"theta\", from = 0.1, to = 0.2, n = 1}\ny = {state = \"dtheta\", from = -0.3, to = -0.1, n = 3}"),
       ":8: jobs\\[1\\].x.n: must be an integer from 2 to 2000"},
      {"orbit wrong type", Job("kind = \"orbit_diagram\"\nx = {param = \"slope\", values = [0.01]}\nfollow = 1"),
       ":5: jobs\\[0\\].follow: must be a boolean"},
      {"orbit negative transient",
       Job("kind = \"orbit_diagram\"\nx = {param = \"slope\", values = [0.01]}\ntransient_strides = -1"),
       ":5: jobs\\[0\\].transient_strides: must be an integer from 0"},
      {"start from a grid job",
       Job("kind = \"orbit_diagram\"\nname = \"o\"\nx = {param = \"slope\", values = [0.01]}\n"
           "[[jobs]]\nkind = \"simulate\"\nstart = \"o\""),
       "'o' is not a simulate, find_cycle, continue, optimize or sweep job", true},
      {"sweep start without point",
       Job("kind = \"sweep\"\nname = \"w\"\nx = {param = \"slope\", values = [0.01]}\n"
           "[[jobs]]\nkind = \"simulate\"\nstart = \"w\""),
       ":8: jobs\\[1\\].start: 'w' is a sweep: choose its point with start_point = K \\(its index, 0 the "
       "first, -1 the last\\) or start_near = VALUE \\(of slope\\)"},
      {"sweep start near in two parameters",
       "model = \"compass_gait\"\n[[jobs]]\nkind = \"sweep\"\nname = \"w\"\n"
       "x = {param = \"slope\", values = [0.04, 0.05, 0.06]}\ny = {param = \"mh\", values = [10.0]}\n"
       "[[jobs]]\nkind = \"simulate\"\nstart = \"w\"\nstart_near = 0.05\n",
       ":10: jobs\\[1\\].start_near: 'w' sweeps two parameters, so start_near cannot choose its point; "
       "give start_point = K \\(the point's index, j \\* 3 \\+ i for x value i and y value j\\)"},
      // Per-job [set], [init], [integrator] and the start at a branch point.
      {"job set unknown parameter", Job("kind = \"simulate\"\nset = {slop = 0.01}"),
       ":4: jobs\\[0\\].set.slop: unknown parameter 'slop' of model simplest_walker", true},
      {"job set wrong type", Job("kind = \"simulate\"\n[jobs.set]\nslope = \"steep\""),
       ":5: jobs\\[0\\].set.slope: must be a number, got a string"},
      {"job init unknown state", Job("kind = \"simulate\"\n[jobs.init]\ntheta = 0.2\nthet = 0.1"),
       ":6: jobs\\[0\\].init.thet: unknown state 'thet'", true},
      {"job init with start",
       Job("kind = \"find_cycle\"\nname = \"c\"\n[[jobs]]\nkind = \"simulate\"\nstart = \"c\"\n"
           "init = {theta = 0.2}"),
       ":8: jobs\\[1\\].init: a job that starts from 'c' starts from its state exactly; remove init"},
      {"job integrator unknown key", Job("kind = \"simulate\"\n[jobs.integrator]\nrtoll = 1e-9"),
       ":5: jobs\\[0\\].integrator.rtoll: unknown key 'rtoll'", true},
      {"job integrator out of range", Job("kind = \"simulate\"\nintegrator = {rtol = 0.5}"),
       ":4: jobs\\[0\\].integrator.rtol: must lie in"},
      {"job integrator unknown method", Job("kind = \"simulate\"\nintegrator = {method = \"euler\"}"),
       ":4: jobs\\[0\\].integrator.method: unknown integrator 'euler'", true},
      {"start point without branch",
       Job("kind = \"find_cycle\"\nname = \"c\"\n[[jobs]]\nkind = \"simulate\"\nstart = \"c\"\n"
           "start_point = 1"),
       ":8: jobs\\[1\\].start_point: start_point chooses a point of a branch or a sweep, but start does not "
       "name a continue or sweep job"},
      {"branch start without point",
       Job("kind = \"continue\"\nname = \"b\"\nparam = \"slope\"\nto = 0.01\n[[jobs]]\n"
           "kind = \"simulate\"\nstart = \"b\""),
       ":9: jobs\\[1\\].start: 'b' is a continue job: choose its point with start_point = K"},
      {"branch start point and near",
       Job("kind = \"continue\"\nname = \"b\"\nparam = \"slope\"\nto = 0.01\n[[jobs]]\n"
           "kind = \"simulate\"\nstart = \"b\"\nstart_point = 0\nstart_near = 0.01"),
       ":11: jobs\\[1\\].start_near: start_point and start_near exclude each other"},
      {"optimal gaits without along", 
       "model = \"actuated_biped\"\n[[jobs]]\nkind = \"optimal_gaits\"\nvary = [\"hip_offset\"]\n",
       ":2: jobs\\[0\\]: an optimal_gaits job needs along"},
      {"optimal gaits along one value", Gaits("{param = \"slope\", from = 0, to = 0.004, n = 1}"),
       ":5: jobs\\[0\\].along: needs at least two values, got 1"},
      {"optimal gaits along one listed value", Gaits("{param = \"slope\", values = [0.002]}"),
       ":5: jobs\\[0\\].along: needs at least two values, got 1"},
      {"optimal gaits along an unknown param", Gaits("{param = \"slop\", values = [0, 0.002]}"),
       ":5: jobs\\[0\\].along.param: unknown parameter 'slop' of model actuated_biped.*"
       "max_multiplier",
       true},
      {"optimal gaits along a varied param", Gaits("{param = \"coship_1\", values = [0, 0.002]}"),
       ":5: jobs\\[0\\].along.param: 'coship_1' is varied too"},
      {"optimal gaits along the bound without cobyla",
       Gaits("{param = \"max_multiplier\", values = [0.8, 0.7]}"),
       ":5: jobs\\[0\\].along: invalid with max_multiplier: .*cobyla"},
      {"optimal gaits along a bound of zero",
       Gaits("{param = \"max_multiplier\", values = [0.8, 0]}", "algorithm = \"cobyla\"\n"),
       ":6: jobs\\[0\\].along: the bound 0 is invalid"},
      {"optimal gaits along the bound it sets",
       Gaits("{param = \"max_multiplier\", values = [0.8, 0.7]}",
             "algorithm = \"cobyla\"\nmax_multiplier = 0.9\n"),
       ":7: jobs\\[0\\].along: sweeps max_multiplier, which the job also sets to 0.9"},
      {"optimal gaits along a slope out of range", Gaits("{param = \"slope\", values = [0, 2]}"),
       ":5: jobs\\[0\\].along: the value 2 of 'slope' is out of range"},
      {"optimal gaits started from", Gaits("{param = \"slope\", values = [0, 0.002]}") +
                                         "name = \"g\"\n[[jobs]]\nkind = \"simulate\"\nstart = \"g\"\n",
       ":9: jobs\\[1\\].start: 'g' is not a simulate, find_cycle, continue, optimize or sweep job",
       true},
      {"branch start point not an integer",
       Job("kind = \"continue\"\nname = \"b\"\nparam = \"slope\"\nto = 0.01\n[[jobs]]\n"
           "kind = \"simulate\"\nstart = \"b\"\nstart_point = 1.5"),
       ":10: jobs\\[1\\].start_point: must be an integer"},
  };
}

INSTANTIATE_TEST_SUITE_P(Cases, ParseStudyBad, ::testing::ValuesIn(BadStudies()),
                         [](const auto& test_info) {
                           std::string n = test_info.param.label;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(ParseStudy, FindCycleShootingKeys) {
  const std::string head = "name = \"s\"\nmodel = \"compass_gait\"\n[[jobs]]\nkind = \"find_cycle\"\n";
  const Study s = ParseStudy(head + "strides = 2\nshooting = \"multiple\"\nsegments = 2\n",
                             "s.toml", &BuiltinModels());
  const FindCycleJob& job = s.jobs.at(0).As<FindCycleJob>();
  EXPECT_EQ(job.shooting, Shooting::kMultiple);
  EXPECT_EQ(job.segments, 2);
  EXPECT_THAT([&] { ParseStudy(head + "shooting = \"double\"\n", "s.toml", &BuiltinModels()); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  HasSubstr("unknown shooting 'double'; known: single, multiple")));
}

}  // namespace

namespace study_test {
// Each grid field as the declarations give it: its key, and a value of the wrong type for it
// (a string for a number or a flag, an integer for a choice or an axis).
struct GridKey {
  std::string key;
  std::string wrong;
};
struct GridKeys {
  std::vector<GridKey>* keys;
  void operator()(const NumberField& f, const std::optional<long>&, const OptionPlaces&) const {
    keys->push_back({f.info.key, "\"x\""});
  }
  void operator()(const NumberField& f, const std::optional<double>&, const OptionPlaces&) const {
    keys->push_back({f.info.key, "\"x\""});
  }
  void operator()(const ChoiceField<FloquetMethod>& f, const std::optional<FloquetMethod>&) const {
    keys->push_back({f.info.key, "3"});
  }
  void operator()(const FlagField& f, const bool&) const { keys->push_back({f.info.key, "\"x\""}); }
  void operator()(const AxisField& f, const std::vector<GridJob::Axis>&) const {
    keys->push_back({f.info.key, "3"});
  }
  void operator()(const LimitField& f, const long&) const { keys->push_back({f.info.key, "\"x\""}); }
};
std::vector<GridKey> DeclaredGridKeys(StudyJobKind kind) {
  std::vector<GridKey> keys;
  const GridJob grid;
  VisitFields(grid, kind, GridKeys{&keys});
  return keys;
}
// A compass-gait study whose second job is a grid job of `kind` with the lines `extra` (a valid
// job without them).
std::string GridStudy(StudyJobKind kind, const std::string& extra) {
  std::string job = std::string("kind = \"") + ToString(kind) + "\"\n";
  if (kind == StudyJobKind::kBasin) {
    job += "start = \"cycle\"\nx = {state = \"dtheta_st\", from = -0.1, to = 0.1, n = 3}\n"
           "y = {state = \"dtheta_sw\", from = -0.1, to = 0.1, n = 3}\n";
  } else {
    job += "x = {param = \"slope\", from = 0.03, to = 0.09, n = 3}\n";
  }
  return "name = \"g\"\nmodel = \"compass_gait\"\n[[jobs]]\nkind = \"find_cycle\"\n"
         "name = \"cycle\"\n[[jobs]]\n" + job + extra;
}
// The message ParseStudy gives for `text`.
std::string ParseMessage(const std::string& text) {
  try {
    ParseStudy(text, "g.toml", &BuiltinModels());
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}
// Each field's default in words, by key.
struct Defaults {
  std::map<std::string, std::string>* out;
  template <typename Field, typename... Members>
  void operator()(const Field& f, Members&...) const { (*out)[f.info.key] = f.info.default_text; }
};
}  // namespace study_test

namespace {

// The grid jobs' keys are their field declarations (VisitFields(GridJob, kind, v) in study.h):
// the known-keys list of an unknown key is the declared keys after the ones every job takes, and
// every declared key is read, its wrong type named at its line with a fix.
TEST(ParseStudy, GridJobKeysAreTheirDeclarations) {
  using namespace study_test;
  const std::map<StudyJobKind, std::string> expected{
      {StudyJobKind::kSweep, "x, y, max_points, floquet, max_iterations, residual_tolerance"},
      {StudyJobKind::kBasin, "x, y, relative, max_strides, tolerance, max_period, max_points"},
      {StudyJobKind::kOrbitDiagram,
       "x, transient_strides, recorded_strides, tolerance, max_period, follow, max_points"}};
  for (const auto& [kind, keys] : expected) {
    std::string declared;
    for (const GridKey& k : DeclaredGridKeys(kind)) {
      declared += (declared.empty() ? "" : ", ") + k.key;
      // The key given twice in one table is a TOML error, so a wrong x or y replaces the valid
      // axis of the base study.
      std::string text = GridStudy(kind, "");
      const std::string line = k.key + " = ";
      const size_t at = text.find("\n" + line);
      if (at != std::string::npos) {
        text.erase(at + 1, text.find('\n', at + 1) - at);
      }
      text += line + k.wrong + "\n";
      EXPECT_THAT(ParseMessage(text),
                  ContainsRegex("^g\\.toml:[0-9]+: jobs\\[1\\]\\." + k.key +
                                ": must be (an integer|a number|a boolean|a string|a table)"))
          << ToString(kind) << " " << k.key;
    }
    EXPECT_EQ(declared, keys) << ToString(kind);
    EXPECT_THAT(ParseMessage(GridStudy(kind, "zzz = 1\n")),
                HasSubstr("known keys here: kind, name, start, start_point, start_near, set, init, "
                          "integrator, " + keys + "; remove it"));
    // And a valid job reads.
    EXPECT_EQ(ParseMessage(GridStudy(kind, "")), "") << ToString(kind);
  }
  // The declared defaults are the scan layer's.
  const GridJob grid;
  std::map<std::string, std::string> defaults;
  VisitFields(grid, StudyJobKind::kBasin, Defaults{&defaults});
  EXPECT_EQ(defaults["max_strides"], std::to_string(BasinOptions{}.max_strides));
  EXPECT_EQ(defaults["max_points"], std::to_string(BasinOptions{}.max_points));
  VisitFields(grid, StudyJobKind::kOrbitDiagram, Defaults{&defaults});
  EXPECT_EQ(defaults["transient_strides"], std::to_string(OrbitDiagramOptions{}.transient_strides));
  EXPECT_EQ(defaults["max_period"], std::to_string(OrbitDiagramOptions{}.max_period));
}

// A bifurcation_curve job's near = VALUE is the typed start of the curve job: the value, exactly,
// of the second parameter `with`.
TEST(ParseStudy, CurveNearIsTheValueOfTheSecondParameter) {
  const Study s = ParseStudy(
      "model = \"compass_gait\"\n[[jobs]]\nkind = \"bifurcation_curve\"\ntype = \"fold\"\n"
      "param = \"mh\"\nto = 11\nwith = \"slope\"\nnear = 0.07660000000000001\n",
      "c.toml", &BuiltinModels());
  const CurveJob& job = s.jobs.at(0).As<CurveJob>();
  ASSERT_TRUE(job.near.has_value());
  EXPECT_EQ(job.near->name, "slope");
  EXPECT_EQ(job.near->value, 0.07660000000000001);
}

// Seeded mutations of a good file: the parser returns or throws InvalidArgument, nothing else
// (no crash, no other exception type); ASan/UBSan builds check the memory side.
TEST(ParseStudy, FuzzedInputEitherParsesOrThrowsInvalidArgument) {
  std::mt19937 rng(20261214);
  const std::string base = kFullStudy;
  int parsed = 0;
  int rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text[at] = static_cast<char>(rng() % 256); break;  // replace a byte
        case 1: text.erase(at, 1 + rng() % 8); break;
        case 2: text.insert(at, 1, "[]=\"'{},.#\n0x"[rng() % 13]); break;
        case 3: text.resize(at); break;  // truncate
      }
    }
    try {
      ParseStudy(text, "fuzz.toml", &BuiltinModels());
      ++parsed;
    } catch (const InvalidArgument& e) {
      ++rejected;
      EXPECT_THAT(e.what(), HasSubstr("fuzz.toml"));
    }
  }
  EXPECT_GT(rejected, 100);  // the mutations do reach the checks
  EXPECT_GT(parsed, 10);     // and some survive (e.g. in the description)
}

// Reading a study takes time linear in its jobs: each job's lookups among the earlier ones (its
// default name, a repeated name, its start) are indexed. A study of n jobs whose last one starts
// from a job that does not exist, read at n and 4n jobs: linear time grows 4-fold, the quadratic
// reading it replaces grew 16-fold (31 s at 100000 jobs).
TEST(ParseStudy, ReadingGrowsLinearlyWithTheJobs) {
  const auto seconds_to_refuse = [](int n) {
    std::string text = "model = \"simplest_walker\"\n";
    for (int k = 0; k < n; ++k) {
      text += k == 0 ? "[[jobs]]\nkind = \"simulate\"\n"
                     : "[[jobs]]\nkind = \"simulate\"\nstart = \"simulate\"\n";
    }
    text += "[[jobs]]\nkind = \"simulate\"\nstart = \"missing\"\n";
    const auto start = std::chrono::steady_clock::now();
    EXPECT_THROW(ParseStudy(text, "big.toml", &BuiltinModels()), InvalidArgument);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  seconds_to_refuse(2000);  // warm up
  const double small = seconds_to_refuse(10000), large = seconds_to_refuse(40000);
  EXPECT_LT(large, 8 * small + 0.5) << small << " s for 10000 jobs, " << large << " s for 40000";
}

TEST(ReadStudyFile, MissingFileOrDirectoryIsBadInput) {
  EXPECT_THROW(ReadStudyFile("/nonexistent/x.toml"), InvalidArgument);
  EXPECT_THROW(ReadStudyFile("/tmp"), InvalidArgument);
  auto message = [](const std::string& path) {
    try {
      ReadStudyFile(path);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("/nonexistent/x.toml"),
              HasSubstr("cannot read study file '/nonexistent/x.toml': it does not exist"));
  EXPECT_THAT(message("/tmp"), HasSubstr("'/tmp': it is a directory"));
  EXPECT_THAT(message("/dev/null"), HasSubstr("'/dev/null': it is not a regular file"));
}

std::vector<std::string> StudyFiles() {
  std::vector<std::string> files;
  if (DIR* d = ::opendir(HYBRIDGAIT_STUDIES_DIR)) {
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.compare(n.size() - 5, 5, ".toml") == 0) {
        files.push_back(std::string(HYBRIDGAIT_STUDIES_DIR) + "/" + n);
      }
    }
    ::closedir(d);
  }
  return files;
}

TEST(StudiesDirectory, EveryStudyParsesAgainstTheBuiltinModels) {
  const std::vector<std::string> files = StudyFiles();
  EXPECT_GE(files.size(), 3u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(CheckStudy(ReadStudyFile(f, &BuiltinModels()), BuiltinModels()));  // and checks
  }
}

// ------------------------------------------------------------------------------ end to end

#ifdef HYBRIDGAIT_CLI_PATH
struct Output {
  int exit_code = -1;  // -1: did not exit normally (a crash)
  std::string out;
  std::string err;
};

using hybridgait::testing::ShellQuote;

std::string ReadText(const std::string& path) { return hybridgait::testing::ReadFileText(path); }

bool Exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

int CountLines(const std::string& text) {
  int n = 0;
  for (const char c : text) n += (c == '\n');
  return n;
}

// Every number in `a` and `b` agrees to `tol` relative to max(1, |x|); the structure and every
// other value are equal. Keys in `skip` are left out at the top level.
void ExpectJsonNear(const Json& a, const Json& b, double tol, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>();
    const double y = b.get<double>();
    EXPECT_LE(std::abs(x - y), tol * std::max(1.0, std::abs(x))) << where << ": " << x << " vs " << y;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << where << "." << it.key();
      ExpectJsonNear(it.value(), b[it.key()], tol, where + "." + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (size_t k = 0; k < a.size(); ++k) {
      ExpectJsonNear(a[k], b[k], tol, where + "[" + std::to_string(k) + "]");
    }
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

class StudyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/hybridgait_study_test.XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { RemoveTree(dir_); }

  static void RemoveTree(const std::string& path) {
    if (DIR* d = ::opendir(path.c_str())) {
      while (const dirent* e = ::readdir(d)) {
        const std::string n = e->d_name;
        if (n == "." || n == "..") continue;
        const std::string p = path + "/" + n;
        struct stat info {};
        if (::lstat(p.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
          RemoveTree(p);
        } else {
          ::unlink(p.c_str());
        }
      }
      ::closedir(d);
    }
    ::rmdir(path.c_str());
  }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  // `s` run by the library's runner in the test's folder, each file listed in `written` first.
  StudyOutcome RunInDir(const Study& s, std::vector<std::string>* written) const {
    StudyRunOptions run;
    run.dir = dir_;
    return RunStudy(s, CheckStudy(s, BuiltinModels()), BuiltinModels(), run, written);
  }

  // Runs the binary in dir_ (so that the default output folder lands there); `env` is put in
  // front of the command ("NAME=VALUE ").
  Output Run(const std::vector<std::string>& args, const std::string& env = "") const {
    std::string command = "cd " + ShellQuote(dir_) + " && " + env + ShellQuote(HYBRIDGAIT_CLI_PATH);
    for (const std::string& a : args) command += " " + ShellQuote(a);
    const hybridgait::testing::CommandOutput r =
        hybridgait::testing::RunCommand(command, dir_ + "/.stderr");
    Output o;
    o.exit_code = r.exit_code;
    o.out = r.out;
    o.err = r.err;
    return o;
  }

  static Json ParseJson(const std::string& text) {
    Json j;
    EXPECT_NO_THROW(j = Json::parse(text)) << text;
    return j;
  }

  std::string dir_;
};

// A small study on the simplest walker: every kind, a start from an earlier job.
const char* const kSmallStudy = R"(
name = "small"
model = "simplest_walker"
[set]
slope = 0.009
[[jobs]]
kind = "find_cycle"
name = "cycle"
[[jobs]]
kind = "simulate"
name = "walk"
strides = 2
[[jobs]]
kind = "simulate"
name = "from_cycle"
start = "cycle"
strides = 1
[[jobs]]
kind = "continue"
name = "branch"
param = "slope"
to = 0.0095
max_points = 4
)";

TEST_F(StudyCli, SmallStudyWritesEveryFileAndAgreesWithTheSubcommands) {
  const std::string file = Write("small.toml", kSmallStudy);
  const Output o = Run({"study", file, "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  EXPECT_EQ(o.err, "");
  const std::string out = dir_ + "/study-small";  // the default folder, in the working directory
  const Json summary = ParseJson(o.out);
  EXPECT_EQ(summary, ParseJson(ReadText(out + "/summary.json")));
  EXPECT_EQ(summary["study"], "small");
  EXPECT_EQ(summary["model"], "simplest_walker");
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["out"], "study-small");
  ASSERT_EQ(summary["jobs"].size(), 4u);
  const std::vector<std::pair<std::string, std::string>> expected{
      {"cycle", "find_cycle"}, {"walk", "simulate"}, {"from_cycle", "simulate"},
      {"branch", "continue"}};
  for (size_t k = 0; k < expected.size(); ++k) {
    const Json& job = summary["jobs"][k];
    EXPECT_EQ(job["name"], expected[k].first);
    EXPECT_EQ(job["kind"], expected[k].second);
    EXPECT_EQ(job["status"], "ok");
    EXPECT_EQ(job["exit_code"], 0);
    for (const auto& [kind, name] : job["files"].items()) {
      EXPECT_EQ(name, expected[k].first + "." + kind);
      EXPECT_TRUE(Exists(out + "/" + name.get<std::string>())) << name;
    }
  }
  EXPECT_EQ(summary["jobs"][0]["files"].size(), 1u);  // json
  EXPECT_EQ(summary["jobs"][1]["files"].size(), 2u);  // json, csv
  EXPECT_EQ(summary["jobs"][3]["files"].size(), 3u);  // json, csv, svg
  EXPECT_EQ(summary["jobs"][2]["start"], "cycle");
  EXPECT_EQ(summary["jobs"][0]["result_status"], "converged");

  // Each job's JSON is what the single subcommand prints.
  const Json cycle = ParseJson(ReadText(out + "/cycle.json"));
  const Output single_cycle = Run({"find-cycle", "simplest_walker", "--set", "slope=0.009", "--json"});
  ASSERT_EQ(single_cycle.exit_code, 0) << single_cycle.err;
  ExpectJsonNear(cycle, ParseJson(single_cycle.out), 1e-12, "cycle");

  Json walk = ParseJson(ReadText(out + "/walk.json"));
  const Output single_walk = Run({"simulate", "simplest_walker", "--set", "slope=0.009",
                                  "--strides", "2", "--out", "walk.csv", "--json"});
  ASSERT_EQ(single_walk.exit_code, 0) << single_walk.err;
  Json single_walk_json = ParseJson(single_walk.out);
  EXPECT_EQ(walk["out"]["path"], "study-small/walk.csv");
  EXPECT_TRUE(walk["out"]["written"].get<bool>());
  walk.erase("out");
  EXPECT_EQ(single_walk_json["out"]["rows"], ParseJson(ReadText(out + "/walk.json"))["out"]["rows"]);
  single_walk_json.erase("out");
  ExpectJsonNear(walk, single_walk_json, 1e-12, "walk");
  EXPECT_EQ(ReadText(out + "/walk.csv"), ReadText(dir_ + "/walk.csv"));

  // A job with start = "cycle" starts from the periodic state exactly, so one stride returns to
  // it (to the cycle's residual).
  const Json from_cycle = ParseJson(ReadText(out + "/from_cycle.json"));
  for (const auto& [name, value] : cycle["state"].items()) {
    EXPECT_EQ(from_cycle["initial_state"][name].get<double>(), value.get<double>()) << name;
    EXPECT_NEAR(from_cycle["final_state"][name].get<double>(), value.get<double>(), 1e-9) << name;
  }

  const Json branch = ParseJson(ReadText(out + "/branch.json"));
  const Output single_branch = Run({"continue", "simplest_walker", "--set", "slope=0.009",
                                    "--param", "slope", "--to", "0.0095", "--max-points", "4",
                                    "--out", "branch.csv", "--json"});
  ASSERT_EQ(single_branch.exit_code, 0) << single_branch.err;
  ExpectJsonNear(branch, ParseJson(single_branch.out), 1e-12, "branch");
  EXPECT_EQ(ReadText(out + "/branch.csv"), ReadText(dir_ + "/branch.csv"));
  EXPECT_THAT(ReadText(out + "/branch.svg"), HasSubstr("<svg"));

  // Without --json: a table on stdout, the same files.
  const Output table = Run({"study", file, "--out", "again"});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("study small (model simplest_walker): 4 jobs, status ok"));
  EXPECT_THAT(table.out, ContainsRegex("cycle +find_cycle +ok +converged +cycle.json"));
  ExpectJsonNear(ParseJson(ReadText(dir_ + "/again/cycle.json")), cycle, 0, "again");
}

// A job starts at a chosen point of a continuation branch (its state exactly, the branch
// parameter at the point's value); a job's own [set] / [init] / [integrator] change that job only.
TEST_F(StudyCli, JobsStartAtBranchPointsAndOverrideTheStudyForThemselvesOnly) {
  const std::string file = Write("points.toml", R"(
name = "points"
model = "simplest_walker"
[set]
slope = 0.009
[integrator]
rtol = 1e-10
[[jobs]]
kind = "continue"
name = "branch"
param = "slope"
to = 0.0095
max_points = 4
[[jobs]]
kind = "simulate"
name = "at_last"
start = "branch"
start_point = -1
strides = 1
[[jobs]]
kind = "simulate"
name = "near_first"
start = "branch"
start_near = 0.0091
strides = 1
[jobs.integrator]
method = "dopri5"
rtol = 1e-9
[[jobs]]
kind = "simulate"
name = "own"
strides = 1
set = {slope = 0.0091}
init = {theta = 0.19}
[[jobs]]
kind = "simulate"
name = "plain"
strides = 1
[[jobs]]
kind = "simulate"
name = "past_end"
start = "branch"
start_point = 9
)");
  const Output o = Run({"study", file, "--out", "points", "--json"});
  ASSERT_EQ(o.exit_code, 3) << o.err << o.out;  // past_end is skipped: the branch is shorter
  const Json summary = ParseJson(o.out);
  ASSERT_EQ(summary["jobs"].size(), 6u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(summary["jobs"][k]["status"], "ok") << k;
  EXPECT_EQ(summary["jobs"][5]["status"], "skipped");
  EXPECT_THAT(summary["jobs"][5]["message"].get<std::string>(),
              HasSubstr("branch 'branch' has 2 points, so start_point = 9 is none of them"));
  const Json branch = ParseJson(ReadText(dir_ + "/points/branch.json"));
  const Json& points = branch["points"];
  ASSERT_EQ(points.size(), 2u);
  ASSERT_LT(points[0]["value"].get<double>(), points[1]["value"].get<double>());
  // Point -1 (the last) and the point nearest 0.0091 (the first): state and slope exactly.
  const std::vector<std::pair<std::string, const Json*>> cases{{"at_last", &points[1]},
                                                                {"near_first", &points[0]}};
  for (const auto& [name, point] : cases) {
    const Json doc = ParseJson(ReadText(dir_ + "/points/" + name + ".json"));
    EXPECT_EQ(doc["parameters"]["slope"].get<double>(), (*point)["value"].get<double>()) << name;
    ASSERT_EQ(doc["initial_state"].size(), (*point)["state"].size()) << name;
    for (const auto& [state, value] : (*point)["state"].items()) {
      EXPECT_EQ(doc["initial_state"][state].get<double>(), value.get<double>()) << name << " " << state;
    }
  }
  const Json at_last = ParseJson(ReadText(dir_ + "/points/at_last.json"));
  const Json near_first = ParseJson(ReadText(dir_ + "/points/near_first.json"));
  const Json own = ParseJson(ReadText(dir_ + "/points/own.json"));
  const Json plain = ParseJson(ReadText(dir_ + "/points/plain.json"));
  EXPECT_EQ(at_last["options"]["method"], "adams");
  EXPECT_EQ(at_last["options"]["rtol"].get<double>(), 1e-10);
  EXPECT_EQ(near_first["options"]["method"], "dopri5");
  EXPECT_EQ(near_first["options"]["rtol"].get<double>(), 1e-9);
  EXPECT_EQ(own["parameters"]["slope"].get<double>(), 0.0091);
  EXPECT_EQ(own["initial_state"]["theta"].get<double>(), 0.19);
  EXPECT_EQ(plain["parameters"]["slope"].get<double>(), 0.009);  // the study's values again
  EXPECT_NE(plain["initial_state"]["theta"].get<double>(), 0.19);
  EXPECT_EQ(plain["options"], at_last["options"]);
}

TEST_F(StudyCli, NumericalFailureIsRecordedTheRestRunsAndExitsThree) {
  // The first job stops after its event budget (a numerical outcome, not bad input).
  const std::string file = Write("fall.toml", R"(
model = "simplest_walker"
[[jobs]]
kind = "simulate"
name = "fall"
strides = 3
max_events = 1
[[jobs]]
kind = "find_cycle"
name = "after_fall"
start = "fall"
[[jobs]]
kind = "simulate"
name = "walk"
raw = 1
)");
  // The unknown key 'raw' is bad input: exit 2, nothing written, no folder made.
  Output o = Run({"study", file, "--out", "res"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("hybridgait study: error: "));
  EXPECT_THAT(o.err, HasSubstr("fall.toml:15: jobs[2].raw: unknown key 'raw'"));
  EXPECT_EQ(o.out, "");
  EXPECT_FALSE(Exists(dir_ + "/res"));

  std::string text = ReadText(file);
  text.resize(text.rfind("raw = 1"));
  Write("fall.toml", text);
  o = Run({"study", file, "--out", "res", "--json"});
  EXPECT_EQ(o.exit_code, 3) << o.err;
  const Json summary = ParseJson(o.out);
  EXPECT_EQ(summary["status"], "failed");
  ASSERT_EQ(summary["jobs"].size(), 3u);
  EXPECT_EQ(summary["jobs"][0]["status"], "failed");
  EXPECT_EQ(summary["jobs"][0]["exit_code"], 3);
  EXPECT_FALSE(summary["jobs"][0]["message"].get<std::string>().empty());
  EXPECT_NE(summary["jobs"][0]["result_status"], "completed");
  EXPECT_TRUE(Exists(dir_ + "/res/fall.json"));
  EXPECT_EQ(summary["jobs"][1]["status"], "skipped");
  EXPECT_THAT(summary["jobs"][1]["message"].get<std::string>(), HasSubstr("'fall'"));
  EXPECT_TRUE(summary["jobs"][1]["files"].empty());
  EXPECT_FALSE(Exists(dir_ + "/res/after_fall.json"));
  EXPECT_EQ(summary["jobs"][2]["status"], "ok");  // the rest still ran
  EXPECT_TRUE(Exists(dir_ + "/res/walk.json"));
  EXPECT_EQ(ParseJson(ReadText(dir_ + "/res/summary.json")), summary);
}

TEST_F(StudyCli, BadInputExitsTwoWithOneLineBeforeWritingAnything) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  Write("junk.toml", std::string("\x00\x01\xff\xfe garbage [[[", 16));
  Write("badmodel.toml", "model = \"walker\"\n[[jobs]]\nkind = \"simulate\"\n");
  // Caught by the subcommand's own checks in the check pass, with the job's place in the file.
  Write("dependent.toml",
        "model = \"simplest_walker\"\n[[jobs]]\nkind = \"simulate\"\n[[jobs]]\n"
        "kind = \"find_cycle\"\nfree = [\"phi\"]\nperiodic = [\"theta\"]\n");
  Write("ok.toml", "model = \"simplest_walker\"\n[[jobs]]\nkind = \"simulate\"\n");
  Write("afile", "x");
  const std::vector<Case> cases{
      {{"study", "missing.toml"}, "cannot read study file 'missing.toml'"},
      {{"study", "junk.toml"}, "junk.toml"},
      {{"study", "badmodel.toml"}, "badmodel.toml:1: model: unknown model 'walker'"},
      {{"study", "dependent.toml"}, "jobs[1]: state 'phi' of model simplest_walker cannot be free"},
      {{"study", "ok.toml", "--out", "afile"}, "'afile': it exists and is not a directory"},
      {{"study", "ok.toml", "--out", "no/such/dir"}, "cannot create the output directory"},
      {{"study"}, "FILE is required"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.size() > 1 ? c.args[1] : "no file");
    const Output o = Run(c.args);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_EQ(CountLines(o.err), 1) << o.err;
    EXPECT_THAT(o.err, HasSubstr(c.message));
    EXPECT_EQ(o.out, "");
  }
  EXPECT_FALSE(Exists(dir_ + "/study-junk"));
  EXPECT_FALSE(Exists(dir_ + "/study-badmodel"));
  EXPECT_FALSE(Exists(dir_ + "/study-dependent"));  // its first job is good: still not run
  EXPECT_FALSE(Exists(dir_ + "/no"));
  const Output ok = Run({"study", "ok.toml"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(Exists(dir_ + "/study-ok/simulate.json"));
  EXPECT_TRUE(Exists(dir_ + "/study-ok/simulate.csv"));
}

// The fastest of the shipped studies, run in full.
TEST_F(StudyCli, CompassGaitStudyRunsAndItsCycleIsWhereTheWalkSettled) {
  const Output o =
      Run({"study", std::string(HYBRIDGAIT_STUDIES_DIR) + "/compass_gait.toml", "--out", "cg", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const Json summary = ParseJson(o.out);
  ASSERT_EQ(summary["jobs"].size(), 2u);
  EXPECT_EQ(summary["jobs"][0]["status"], "ok");
  EXPECT_EQ(summary["jobs"][1]["status"], "ok");
  const Json walk = ParseJson(ReadText(dir_ + "/cg/walk.json"));
  const Json cycle = ParseJson(ReadText(dir_ + "/cg/cycle.json"));
  EXPECT_EQ(walk["strides"], 40);
  EXPECT_EQ(walk["initial_state"]["dtheta_sw"], -2.0);
  EXPECT_TRUE(cycle["converged"].get<bool>());
  EXPECT_TRUE(cycle["floquet"]["stable"].get<bool>());
  // A stable gait attracts the walk: after 40 strides the state is close to the periodic one.
  for (const auto& [name, value] : cycle["state"].items()) {
    EXPECT_NEAR(walk["final_state"][name].get<double>(), value.get<double>(), 1e-3) << name;
  }
}

// The actuated biped's level-ground study, run in full (about a second): the gait and a branch
// in hip_offset that starts at it, stable throughout, stride time falling with the torque.
TEST_F(StudyCli, ActuatedBipedLevelStudyFollowsTheGaitInTheTorque) {
  const Output o = Run({"study", std::string(HYBRIDGAIT_STUDIES_DIR) + "/actuated_biped_level.toml",
                        "--out", "ab", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const Json cycle = ParseJson(ReadText(dir_ + "/ab/cycle.json"));
  const Json branch = ParseJson(ReadText(dir_ + "/ab/offset_branch.json"));
  EXPECT_TRUE(cycle["converged"].get<bool>());
  EXPECT_NEAR(cycle["outputs"]["COT"].get<double>(), 0.0196533, 1e-6);
  const Json& points = branch["points"];
  ASSERT_GE(points.size(), 3u);
  EXPECT_NEAR(points[0]["value"].get<double>(), 0.012, 1e-12);
  EXPECT_NEAR(points[points.size() - 1]["value"].get<double>(), 0.008, 1e-9);
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_TRUE(points[i]["stable"].get<bool>()) << i;
    if (i > 0) {
      EXPECT_LT(points[i]["stride_time"].get<double>(), points[i - 1]["stride_time"].get<double>());
    }
  }
}

// The shipped optimize study: the default gait, then COT lowered in a few evaluations; the job's
// document is what `hybridgait optimize` prints for the same flags, and its start is the gait the
// find_cycle job found.
TEST_F(StudyCli, QuadrupedOptimizeStudyLowersCostOfTransportAsTheSubcommandDoes) {
  const Output o = Run({"study", std::string(HYBRIDGAIT_STUDIES_DIR) +
                                     "/bounding_quadruped_optimize.toml", "--out", "q", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const Json summary = ParseJson(o.out);
  ASSERT_EQ(summary["jobs"].size(), 2u);
  EXPECT_EQ(summary["jobs"][1]["kind"], "optimize");
  EXPECT_EQ(summary["jobs"][1]["status"], "ok");
  EXPECT_EQ(summary["jobs"][1]["result_status"], "optimized");
  EXPECT_EQ(summary["jobs"][1]["files"]["json"], "cot.json");
  const Json gait = ParseJson(ReadText(dir_ + "/q/gait.json"));
  const Json cot = ParseJson(ReadText(dir_ + "/q/cot.json"));
  EXPECT_EQ(cot["objective"], "COT");
  EXPECT_EQ(cot["algorithm"], "bobyqa");
  EXPECT_NEAR(cot["start_objective"].get<double>(), 0.18690805, 1e-7);  // the default gait
  EXPECT_NEAR(cot["start_objective"].get<double>(), gait["outputs"]["COT"].get<double>(), 1e-9);
  EXPECT_LT(cot["final_objective"].get<double>(), cot["start_objective"].get<double>() - 1e-2);
  EXPECT_LE(cot["periodicity_residual"].get<double>(), 1e-9);
  EXPECT_EQ(cot["evaluations"].get<int>(), 3);
  const double a = cot["parameters"]["sinalphaF_1"].get<double>();
  EXPECT_GE(a, 0.0);
  EXPECT_LE(a, 0.3);
  EXPECT_EQ(cot["bounds"]["sinalphaF_1"], Json::array({0.0, 0.3}));

  const Output single = Run({"optimize", "bounding_quadruped", "--objective", "COT", "--vary",
                             "sinalphaF_1", "--bounds", "sinalphaF_1=0:0.3", "--algorithm",
                             "bobyqa", "--max-evals", "3", "--floquet", "none", "-q", "--json"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(single.err, "");
  ExpectJsonNear(cot, ParseJson(single.out), 1e-12, "cot");
  EXPECT_THAT(ReadText(dir_ + "/q/index.html"), HasSubstr("COT optimized"));
}

// A job that starts from an optimize job starts from the optimized gait's periodic state exactly,
// with the optimized parameters (its own [jobs.set] on top): one stride returns to the state, and
// the cycle found from it is the optimized one.
TEST_F(StudyCli, JobStartsFromTheOptimizedGaitWithTheOptimizedParameters) {
  const std::string file = Write("opt.toml", R"(model = "simplest_walker"
[[jobs]]
kind = "optimize"
name = "o"
objective = "stride_time"
vary = ["slope"]
bounds = { slope = [0.006, 0.012] }
max_evals = 4
floquet = "none"
[[jobs]]
kind = "simulate"
name = "walk"
start = "o"
strides = 1
[[jobs]]
kind = "find_cycle"
name = "again"
start = "o"
floquet = "none"
[[jobs]]
kind = "simulate"
name = "steeper"
start = "o"
set = { slope = 0.011 }
)");
  const Output o = Run({"study", file, "--out", "opt", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const Json summary = ParseJson(o.out);
  for (const Json& job : summary["jobs"]) EXPECT_EQ(job["status"], "ok") << job;
  EXPECT_EQ(summary["jobs"][1]["start"], "o");
  const Json opt = ParseJson(ReadText(dir_ + "/opt/o.json"));
  ASSERT_EQ(opt["status"], "optimized");
  const double slope = opt["parameters"]["slope"].get<double>();
  EXPECT_NE(slope, 0.009);  // moved from the default, so the parameter really comes from o
  const Json& gait = opt["cycle"]["state"];
  const Json walk = ParseJson(ReadText(dir_ + "/opt/walk.json"));
  EXPECT_EQ(walk["parameters"]["slope"].get<double>(), slope);
  const Json again = ParseJson(ReadText(dir_ + "/opt/again.json"));
  EXPECT_EQ(again["parameters"]["slope"].get<double>(), slope);
  for (const auto& [name, value] : gait.items()) {
    EXPECT_EQ(walk["initial_state"][name].get<double>(), value.get<double>()) << name;
    EXPECT_NEAR(walk["final_state"][name].get<double>(), value.get<double>(), 1e-8) << name;
    EXPECT_NEAR(again["state"][name].get<double>(), value.get<double>(), 1e-8) << name;
  }
  // The job's own set on top of the optimized parameters; the state is still the gait's.
  const Json steeper = ParseJson(ReadText(dir_ + "/opt/steeper.json"));
  EXPECT_EQ(steeper["parameters"]["slope"].get<double>(), 0.011);
  EXPECT_EQ(steeper["initial_state"]["theta"].get<double>(), gait["theta"].get<double>());
}

// A job starts from a sweep's point: the cycle at that grid point, exactly, with the swept
// parameters at the point's values (start_near for one swept parameter, start_point for two); a
// point without a cycle skips the job that starts from it.
TEST_F(StudyCli, JobStartsFromASweepPointWithItsParameters) {
  const std::string file = Write("sw.toml", R"(model = "compass_gait"
[[jobs]]
kind = "sweep"
name = "line"
x = {param = "slope", values = [0.045, 0.05, 0.055]}
[[jobs]]
kind = "simulate"
name = "walk"
start = "line"
start_near = 0.0551
strides = 1
[[jobs]]
kind = "sweep"
name = "grid"
x = {param = "slope", values = [0.045, 0.05]}
y = {param = "mh", values = [10.0, 12.0]}
[[jobs]]
kind = "find_cycle"
name = "again"
start = "grid"
start_point = -2
floquet = "none"
[[jobs]]
kind = "simulate"
name = "none"
start = "grid"
start_point = 7
)");
  const Output o = Run({"study", file, "--out", "sw", "--json"});
  ASSERT_EQ(o.exit_code, 3) << o.err << o.out;  // the last job is skipped: the grid has 4 points
  const Json summary = ParseJson(o.out);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(summary["jobs"][k]["status"], "ok") << summary["jobs"][k];
  EXPECT_EQ(summary["jobs"][4]["status"], "skipped");
  EXPECT_THAT(summary["jobs"][4]["message"].get<std::string>(),
              HasSubstr("sweep 'grid' has 4 points, so start_point = 7 is none of them"));
  const Json line = ParseJson(ReadText(dir_ + "/sw/line.json"));
  const Json& last = line["points"][2];  // slope 0.055, nearest to 0.0551
  ASSERT_EQ(last["status"], "converged");
  const Json walk = ParseJson(ReadText(dir_ + "/sw/walk.json"));
  EXPECT_EQ(walk["parameters"]["slope"].get<double>(), 0.055);
  for (const auto& [name, value] : last["state"].items()) {
    EXPECT_EQ(walk["initial_state"][name].get<double>(), value.get<double>()) << name;
    EXPECT_NEAR(walk["final_state"][name].get<double>(), value.get<double>(), 1e-8) << name;
  }
  // start_point = -2 of the 2 x 2 grid: point 2, slope 0.045 and mh 12.
  const Json grid = ParseJson(ReadText(dir_ + "/sw/grid.json"));
  const Json& p2 = grid["points"][2];
  ASSERT_EQ(p2["status"], "converged");
  const Json again = ParseJson(ReadText(dir_ + "/sw/again.json"));
  EXPECT_EQ(again["parameters"]["slope"].get<double>(), 0.045);
  EXPECT_EQ(again["parameters"]["mh"].get<double>(), 12.0);
  for (const auto& [name, value] : p2["state"].items()) {
    EXPECT_NEAR(again["state"][name].get<double>(), value.get<double>(), 1e-9) << name;
  }
  EXPECT_LE(again["iterations"].get<int>(), 1);  // started on the cycle
}

// An orbit diagram of the simplest walker at one slope, started from the job "cycle": the
// attractor there is the period-one cycle.
const char* const kOrbitDiagramJob = R"([[jobs]]
kind = "orbit_diagram"
name = "od"
start = "cycle"
x = {param = "slope", values = [0.009]}
transient_strides = 2
recorded_strides = 4
max_period = 2
)";

// The library's runner without the command line: a job starts from the typed result of an earlier
// one, a grid job runs through the library's own grid runner (no callback), and every file it
// writes was listed in `written` first.
TEST_F(StudyCli, LibraryRunStudyStartsJobsFromTypedResults) {
  using namespace hybridgait;
  const Study s = ParseStudy(R"(model = "simplest_walker"
[[jobs]]
kind = "find_cycle"
name = "cycle"
floquet = "none"
[[jobs]]
kind = "simulate"
name = "walk"
start = "cycle"
strides = 1
)" + std::string(kOrbitDiagramJob), "lib.toml", &BuiltinModels());
  std::vector<std::string> written;
  const StudyOutcome out = RunInDir(s, &written);
  EXPECT_EQ(out.status, StudyStatus::kOk);
  ASSERT_EQ(out.records.size(), 3u);
  for (const StudyJobRecord& r : out.records) {
    EXPECT_EQ(r.status, StudyJobStatus::kOk) << r.message;
    EXPECT_EQ(r.exit_code, 0);
  }
  EXPECT_EQ(out.records[2].result_status, "complete");
  EXPECT_EQ(DumpJson(out.summary), ReadText(dir_ + "/summary.json"));
  EXPECT_EQ(out.checkpoints, std::vector<std::string>{dir_ + "/od.checkpoint"});
  for (const char* f : {"summary.json", "cycle.json", "walk.json", "walk.csv", "od.json",
                        "od.csv", "od.svg"}) {
    EXPECT_TRUE(Exists(dir_ + "/" + f)) << f;
    EXPECT_NE(std::find(written.begin(), written.end(), dir_ + "/" + f), written.end()) << f;
  }
  const Json cycle = ParseJson(ReadText(dir_ + "/cycle.json"));
  const Json walk = ParseJson(ReadText(dir_ + "/walk.json"));
  ASSERT_TRUE(cycle["converged"].get<bool>());
  for (const auto& [name, value] : cycle["state"].items()) {
    EXPECT_EQ(walk["initial_state"][name].get<double>(), value.get<double>()) << name;
    EXPECT_NEAR(walk["final_state"][name].get<double>(), value.get<double>(), 1e-9) << name;
  }
  // From the cycle, the orbit diagram's attractor at its slope is the period-one cycle itself.
  const Json od = ParseJson(ReadText(dir_ + "/od.json"));
  ASSERT_EQ(od["points"].size(), 1u);
  EXPECT_EQ(od["points"][0]["period"], 1) << od["points"][0];
}

// ------------------------------------------------------------------------------ grid jobs

// Each job is resolved once, by CheckStudy: RunStudy runs what it resolved (here changed in
// between, so that a second resolution would show), completed with the start and the directory.
TEST_F(StudyCli, LibraryRunStudyRunsTheJobsAsCheckStudyResolvedThem) {
  const Study s = ParseStudy(R"(model = "simplest_walker"
[[jobs]]
kind = "simulate"
name = "walk"
strides = 1
[[jobs]]
kind = "simulate"
name = "on"
start = "walk"
strides = 1
)", "once.toml", &BuiltinModels());
  CheckedStudy checked = CheckStudy(s, BuiltinModels());
  ASSERT_EQ(checked.jobs.size(), 2u);
  std::get<ResolvedSimulateJob>(checked.jobs[0]).strides = 2;
  std::get<ResolvedSimulateJob>(checked.jobs[1]).strides = 3;
  StudyRunOptions run;
  run.dir = dir_;
  std::vector<std::string> written;
  const StudyOutcome out = RunStudy(s, std::move(checked), BuiltinModels(), run, &written);
  ASSERT_EQ(out.status, StudyStatus::kOk);
  const Json walk = ParseJson(ReadText(dir_ + "/walk.json"));
  const Json on = ParseJson(ReadText(dir_ + "/on.json"));
  EXPECT_EQ(walk["strides_requested"], 2);
  EXPECT_EQ(on["strides_requested"], 3);
  EXPECT_EQ(walk["out"]["path"], dir_ + "/walk.csv");  // the directory added when it runs
  // The second job started where the first ended (its start completed the resolved job).
  EXPECT_EQ(on["initial_state"], walk["final_state"]);
  CheckedStudy wrong;
  EXPECT_THROW(RunStudy(s, std::move(wrong), BuiltinModels(), run, &written), InvalidArgument);
}

// The report is made from the run's typed results, not from the files the run wrote: with every
// job file altered or removed after the run, WriteStudyReport gives the same page, byte for byte,
// with the numbers and pictures of the results.
TEST_F(StudyCli, LibraryReportComesFromTypedResultsNotFromTheFolder) {
  using namespace hybridgait;
  const Study s = ParseStudy(R"(model = "simplest_walker"
[[jobs]]
kind = "find_cycle"
name = "cycle"
[[jobs]]
kind = "continue"
name = "branch"
start = "cycle"
param = "slope"
to = 0.0095
max_points = 3
)" + std::string(kOrbitDiagramJob), "report.toml", &BuiltinModels());
  std::vector<std::string> written;
  const StudyOutcome out = RunInDir(s, &written);
  ASSERT_EQ(out.status, StudyStatus::kOk);
  ASSERT_EQ(out.results.size(), 3u);
  ASSERT_TRUE(std::holds_alternative<FindCycleJobResult>(out.results[0]));
  const SimulatorOptions sim = ResolveIntegratorFlags(StudyIntegratorFlags(s.integrator), SimulatorOptions{});
  WriteStudyReport(s, dir_, out, sim, BuiltinModels());
  const std::string page = ReadText(dir_ + "/index.html");
  const CycleResult& cycle = std::get<FindCycleJobResult>(out.results[0]).cycle;
  char stride_time[32];
  std::snprintf(stride_time, sizeof stride_time, "%.10g", cycle.stride_time);
  EXPECT_THAT(page, HasSubstr(stride_time));
  EXPECT_THAT(page, HasSubstr("Branch of branch"));
  EXPECT_THAT(page, HasSubstr("Orbit diagram od"));
  EXPECT_THAT(page, HasSubstr("strides at real time (animated SVG)"));
  // Every job file altered or removed: the documents and pictures the page was made from.
  for (const char* f : {"cycle.json", "branch.json", "branch.svg", "od.json"}) {
    std::ofstream(dir_ + "/" + f, std::ios::trunc) << "{\"stride_time\": 99, \"points\": []}\n<svg>x</svg>";
  }
  ASSERT_EQ(std::remove((dir_ + "/od.svg").c_str()), 0);
  std::remove((dir_ + "/index.html").c_str());
  WriteStudyReport(s, dir_, out, sim, BuiltinModels());
  EXPECT_EQ(ReadText(dir_ + "/index.html"), page);
}

// A shipped study with its grid made smaller: every (from, to) pair of `edits` replaced once.
std::string Reduced(const std::string& file, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadText(std::string(HYBRIDGAIT_STUDIES_DIR) + "/" + file);
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << file << ": " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

const std::vector<std::pair<std::string, std::string>> kSmallCompass = {
    {"from = 0.03, to = 0.09, n = 13", "from = 0.03, to = 0.09, n = 4"},
    {"values = [5.0, 7.5, 10.0, 12.5, 15.0, 20.0]", "values = [10.0, 20.0]"}};

TEST_F(StudyCli, CompassGaitSweepMapsStabilityOverSlopeAndMassRatio) {
  const std::string file = Write("cg.toml", Reduced("compass_gait_sweep.toml", kSmallCompass));
  const Output o = Run({"study", file, "--out", "cg", "--json", "-q"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  EXPECT_EQ(o.err, "");
  const Json summary = ParseJson(o.out);
  EXPECT_EQ(summary["jobs"][1]["kind"], "sweep");
  EXPECT_EQ(summary["jobs"][1]["result_status"], "complete");
  const Json doc = ParseJson(ReadText(dir_ + "/cg/slope_mass.json"));
  ASSERT_EQ(doc["points"].size(), 8u);
  EXPECT_EQ(doc["parameters"], Json::array({"slope", "mh"}));
  // Point k = j * 4 + i at (slope_i, mh_j): stable at gentle slopes, unstable at 0.09 (Goswami et
  // al.'s loss of stability with the slope), the stride outputs of the model at every point.
  for (const Json& p : doc["points"]) {
    EXPECT_EQ(p["status"], "converged") << p;
    EXPECT_TRUE(p["outputs"].contains("speed"));
  }
  EXPECT_EQ(doc["points"][1]["values"]["slope"].get<double>(), 0.05);
  EXPECT_EQ(doc["points"][1]["values"]["mh"].get<double>(), 10.0);
  EXPECT_TRUE(doc["points"][1]["stable"].get<bool>());
  EXPECT_NEAR(doc["points"][1]["max_abs_multiplier"].get<double>(), 0.5821, 1e-3);
  EXPECT_FALSE(doc["points"][3]["stable"].get<bool>());
  EXPECT_GT(doc["points"][3]["max_abs_multiplier"].get<double>(), 1.0);
  // The sweep's (0.0525 is the default) cycle at slope 0.05 is find-cycle's there.
  const Output single = Run({"find-cycle", "compass_gait", "--set", "slope=0.05", "--json"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const Json cycle = ParseJson(single.out);
  for (const auto& [name, value] : cycle["state"].items()) {
    EXPECT_NEAR(doc["points"][1]["state"][name].get<double>(), value.get<double>(), 1e-8) << name;
  }
  EXPECT_NEAR(doc["points"][1]["max_abs_multiplier"].get<double>(), cycle["floquet"]["max_abs"].get<double>(), 1e-6);
  const std::string csv = ReadText(dir_ + "/cg/slope_mass.csv");
  EXPECT_EQ(CountLines(csv), 9);
  EXPECT_THAT(csv, HasSubstr("index,slope,mh,status,start,iterations,stable,max_abs_multiplier,stride_time"));
  const std::string svg = ReadText(dir_ + "/cg/slope_mass.svg");
  EXPECT_THAT(svg, HasSubstr("stability boundary"));
  EXPECT_FALSE(Exists(dir_ + "/cg/slope_mass.checkpoint"));  // removed once the study ran through
  EXPECT_THAT(ReadText(dir_ + "/cg/index.html"), HasSubstr("Sweep slope_mass"));
}

TEST_F(StudyCli, GridResultsAreByteIdenticalOnOneAndTwoThreads) {
  const std::string file = Write("cg.toml", Reduced("compass_gait_sweep.toml", kSmallCompass));
  const Output one = Run({"study", file, "--out", "one", "-q", "--threads", "1"});
  const Output two = Run({"study", file, "--out", "two", "-q", "--threads", "2"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  for (const char* f : {"slope_mass.json", "slope_mass.csv", "slope_mass.svg", "cycle.json"}) {
    EXPECT_EQ(ReadText(dir_ + "/one/" + f), ReadText(dir_ + "/two/" + f)) << f;
  }
  const Output bad = Run({"study", file, "--threads", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--threads"));
}

TEST_F(StudyCli, KilledGridStudyResumesToTheSameFiles) {
  const std::string file = Write("cg.toml", Reduced("compass_gait_sweep.toml", kSmallCompass));
  const Output whole = Run({"study", file, "--out", "whole", "-q"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  // Killed (by the test hook, as abruptly as a kill) after 3 of the 8 points.
  const Output killed = Run({"study", file, "--out", "cut", "-q"}, "HYBRIDGAIT_TEST_KILL_AFTER_POINTS=3 ");
  EXPECT_EQ(killed.exit_code, 137) << killed.err;
  const std::string checkpoint = ReadText(dir_ + "/cut/slope_mass.checkpoint");
  EXPECT_EQ(CountLines(checkpoint), 4);  // the header and 3 points
  EXPECT_FALSE(Exists(dir_ + "/cut/slope_mass.json"));
  // Killed again after 2 more: the second run starts from the checkpoint.
  const Output again = Run({"study", file, "--out", "cut", "-q", "--resume"},
                           "HYBRIDGAIT_TEST_KILL_AFTER_POINTS=2 ");
  EXPECT_EQ(again.exit_code, 137) << again.err;
  EXPECT_EQ(CountLines(ReadText(dir_ + "/cut/slope_mass.checkpoint")), 6);
  const Output resumed = Run({"study", file, "--out", "cut", "-q", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* f : {"slope_mass.json", "slope_mass.csv", "slope_mass.svg", "summary.json"}) {
    std::string a = ReadText(dir_ + "/whole/" + f), b = ReadText(dir_ + "/cut/" + f);
    if (std::string(f) == "summary.json") {  // names its own folder
      a = ParseJson(a)["jobs"].dump();
      b = ParseJson(b)["jobs"].dump();
    }
    EXPECT_EQ(a, b) << f;
  }
  // A checkpoint of other inputs is refused, naming the fix.
  Write("other.toml", Reduced("compass_gait_sweep.toml", {{"n = 13", "n = 5"}}));
  const Output cut = Run({"study", "other.toml", "--out", "other", "-q"}, "HYBRIDGAIT_TEST_KILL_AFTER_POINTS=1 ");
  EXPECT_EQ(cut.exit_code, 137);
  Write("other.toml", Reduced("compass_gait_sweep.toml", {{"n = 13", "n = 6"}}));
  const Output refused = Run({"study", "other.toml", "--out", "other", "-q", "--resume"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("belongs to other inputs"));
}

TEST_F(StudyCli, PassiveBipedBasinContainsTheCycleAndExcludesFalls) {
  const std::string file = Write("basin.toml", Reduced("passive_biped_basin.toml",
                                                       {{"n = 25", "n = 7"}, {"n = 25", "n = 7"}}));
  const Output o = Run({"study", file, "--out", "b", "-q"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json doc = ParseJson(ReadText(dir_ + "/b/basin.json"));
  const Json cycle = ParseJson(ReadText(dir_ + "/b/cycle.json"));
  ASSERT_EQ(doc["cells"].size(), 49u);
  EXPECT_EQ(doc["cycle"], cycle["state"]);
  const Json& centre = doc["cells"][3 * 7 + 3];  // offset 0 in both rates: the cycle itself
  EXPECT_EQ(centre["outcome"], "returns");
  EXPECT_NEAR(centre["dgamma"].get<double>(), cycle["state"]["dgamma"].get<double>(), 1e-15);
  EXPECT_GT(doc["counts"]["falls"].get<int>(), 0);
  const double f = doc["return_fraction"].get<double>();
  EXPECT_GT(f, 0.05);
  EXPECT_LT(f, 0.95);
  EXPECT_EQ(CountLines(ReadText(dir_ + "/b/basin.csv")), 50);
  EXPECT_THAT(ReadText(dir_ + "/b/basin.svg"), HasSubstr("circle: the cycle"));
}

TEST_F(StudyCli, SimplestWalkerOrbitDiagramDoublesItsPeriod) {
  const std::string file = Write("od.toml", Reduced("simplest_walker_orbit_diagram.toml",
                                                    {{"n = 101", "n = 5"}, {"transient_strides = 600", "transient_strides = 400"}}));
  const Output o = Run({"study", file, "--out", "od", "-q"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json doc = ParseJson(ReadText(dir_ + "/od/orbits.json"));
  ASSERT_EQ(doc["points"].size(), 5u);  // slopes 0.009, 0.0115, 0.014, 0.0165, 0.019
  EXPECT_EQ(doc["coordinates"], Json::array({"theta", "dtheta"}));
  EXPECT_EQ(doc["points"][0]["period"], 1);
  EXPECT_EQ(doc["points"][2]["period"], 1);  // below the doubling at 0.0151
  EXPECT_GE(doc["points"][3]["period"].get<int>(), 2);  // above it
  EXPECT_NE(doc["points"][4]["status"], "periodic");  // chaos or a fall
  EXPECT_NEAR(doc["points"][0]["states"][0][0].get<double>(), 0.20031090049483, 1e-6);
  EXPECT_THAT(ReadText(dir_ + "/od/orbits.svg"), HasSubstr("after the transient"));
}

// A bifurcation_curve job: the curve subcommand's JSON, its CSV and SVG in the study folder, and
// the parameter-plane picture with the curve's start in the report.
TEST_F(StudyCli, BifurcationCurveJobIsTheCurveSubcommandInTheStudyFolder) {
  const std::string file = Write("curve.toml", R"(
name = "curve"
model = "compass_gait"
[[jobs]]
kind = "bifurcation_curve"
name = "pd"
type = "period_doubling"
param = "mh"
to = 10.05
with = "slope"
near = 0.0766
max_points = 5
)");
  const Output o = Run({"study", file, "--out", "c", "-q"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json summary = ParseJson(ReadText(dir_ + "/c/summary.json"));
  ASSERT_EQ(summary["jobs"].size(), 1u);
  EXPECT_EQ(summary["jobs"][0]["kind"], "bifurcation_curve");
  EXPECT_EQ(summary["jobs"][0]["result_status"], "reached_end");
  EXPECT_EQ(summary["jobs"][0]["files"].size(), 3u);
  const Json doc = ParseJson(ReadText(dir_ + "/c/pd.json"));
  const Output single = Run({"curve", "compass_gait", "--type", "period_doubling", "--param", "mh",
                             "--to", "10.05", "--with", "slope", "--near", "slope=0.0766",
                             "--max-points", "5", "--out", "pd.csv", "--json"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  ExpectJsonNear(doc, ParseJson(single.out), 1e-12, "pd");
  EXPECT_EQ(ReadText(dir_ + "/c/pd.csv"), ReadText(dir_ + "/pd.csv"));
  EXPECT_EQ(doc["points"].back()["values"]["mh"], 10.05);
  const std::string report = ReadText(dir_ + "/c/index.html");
  EXPECT_THAT(report, HasSubstr("Bifurcation curve pd in the parameter plane"));
  EXPECT_THAT(report, HasSubstr("start slope"));
  EXPECT_THAT(ReadText(dir_ + "/c/pd.svg"), HasSubstr("<svg"));
}

// The quadruped's sweep at one of its values (each gait costs seconds; the warm starts along a
// chain are tested on the compass gait above).
TEST_F(StudyCli, BoundingQuadrupedSweepFindsTheGaitWithItsOutputs) {
  const std::string file = Write("q.toml", Reduced("bounding_quadruped_sweep.toml",
                                                   {{"values = [0.0, 0.02, 0.04, 0.06]", "values = [0.0]"}}));
  const Output o = Run({"study", file, "--out", "q", "-q"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json doc = ParseJson(ReadText(dir_ + "/q/front_hip.json"));
  ASSERT_EQ(doc["points"].size(), 1u);
  const Json& p = doc["points"][0];
  EXPECT_EQ(p["status"], "converged") << p;
  EXPECT_EQ(p["start"], "guess");
  EXPECT_EQ(p["values"]["sinalphaF_1"].get<double>(), 0.0);
  for (const char* out : {"stride_time", "speed", "COT"}) EXPECT_GT(p["outputs"][out].get<double>(), 0.0) << out;
  EXPECT_GT(p["max_abs_multiplier"].get<double>(), 0.0);
  EXPECT_FALSE(p["multipliers"].empty());
  EXPECT_THAT(ReadText(dir_ + "/q/front_hip.svg"), HasSubstr("no cycle found"));  // the line plot's key
}

TEST_F(StudyCli, BadGridJobExitsTwoNamingTheJobAndWritesNothing) {
  Write("range.toml", Job("kind = \"sweep\"\nx = {param = \"slope\", values = [0.01, 2.0]}"));
  const Output o = Run({"study", "range.toml"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("range.toml:2: jobs[0]"));
  EXPECT_THAT(o.err, HasSubstr("'slope' = 2"));
  EXPECT_FALSE(Exists(dir_ + "/study-range"));
  Write("grid.toml", Job("kind = \"sweep\"\nx = {param = \"slope\", values = [0.01]}\nmax_points = 0"));
  const Output g = Run({"study", "grid.toml"});
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_THAT(g.err, HasSubstr("grid.toml:5: jobs[0].max_points"));
  EXPECT_FALSE(Exists(dir_ + "/study-grid"));
}
// Optimal gaits along the slope: each value's optimum at least as good as a cold-started
// `optimize` there (the first value is one: the same run, to 1e-12), the second warm-started from
// the first's optimum exactly, the JSON and the CSV the same numbers, and the plot in the report.
TEST_F(StudyCli, OptimalGaitsAlongASlopeWarmStartAndBeatColdStarts) {
  const char* const keys = R"(vary = ["hip_offset", "coship_1"]
bounds = { hip_offset = [0.008, 0.016], coship_1 = [-0.01, 0.016] }
algorithm = "cobyla"
max_evals = 30
floquet = "exact"
)";
  const std::vector<double> slopes{0.0, 0.003};
  const std::vector<std::string> slope_texts{"0", "0.003"};
  const std::string file = Write("gaits.toml", std::string("model = \"actuated_biped\"\n[[jobs]]\n"
                                                           "kind = \"optimal_gaits\"\nname = \"g\"\n") +
                                                   keys + "along = {param = \"slope\", values = [0, 0.003]}\n");
  const Output o = Run({"study", file, "--out", "g", "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const Json summary = ParseJson(o.out);
  EXPECT_EQ(summary["jobs"][0]["kind"], "optimal_gaits");
  EXPECT_EQ(summary["jobs"][0]["result_status"], "complete");
  const Json g = ParseJson(ReadText(dir_ + "/g/g.json"));
  ASSERT_EQ(g["points"].size(), slopes.size());
  EXPECT_EQ(g["param"], "slope");
  EXPECT_EQ(g["succeeded"], 2);
  // Tolerance of "at least as good": COBYLA stops at xtol_rel 1e-8 of the unit box, where the
  // objective is flat to far below 1e-7 of its value.
  constexpr double kAsGood = 1e-7;
  for (size_t k = 0; k < slopes.size(); ++k) {
    SCOPED_TRACE("slope " + std::to_string(slopes[k]));
    const Json& p = g["points"][k];
    EXPECT_EQ(p["value"].get<double>(), slopes[k]);
    EXPECT_EQ(p["status"], "optimized");
    const Output cold = Run({"optimize", "actuated_biped", "--set", "slope=" + slope_texts[k],
                             "--vary", "hip_offset,coship_1", "--bounds", "hip_offset=0.008:0.016",
                             "--bounds", "coship_1=-0.01:0.016", "--algorithm", "cobyla",
                             "--max-evals", "30", "--floquet", "exact", "-q", "--json"});
    ASSERT_EQ(cold.exit_code, 0) << cold.err;
    const Json c = ParseJson(cold.out);
    const double warm = p["final_objective"].get<double>();
    EXPECT_LE(warm, c["final_objective"].get<double>() * (1 + kAsGood));
    if (k == 0) {  // a cold start itself
      EXPECT_TRUE(p["warm_start"].is_null());
      Json same = p;
      same.erase("value");
      same.erase("warm_start");
      Json cold_doc = c;
      cold_doc.erase("model");
      ExpectJsonNear(same, cold_doc, 1e-12, "point 0");
    } else {  // from the previous optimum: its parameters and its gait
      EXPECT_EQ(p["warm_start"], 0);
      EXPECT_EQ(p["start_parameters"], g["points"][k - 1]["parameters"]);
      EXPECT_LE(warm, p["start_objective"].get<double>());
    }
  }
  // The CSV: one row per value, the JSON's numbers to the last digit.
  std::istringstream csv(ReadText(dir_ + "/g/g.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "slope,COT,hip_offset,coship_1,final_max_abs_multiplier,"
                  "final_stability_measure,status,evaluations");
  for (size_t k = 0; k < slopes.size(); ++k) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 8u) << line;
    const Json& p = g["points"][k];
    EXPECT_EQ(std::stod(cells[0]), p["value"].get<double>());
    EXPECT_EQ(std::stod(cells[1]), p["final_objective"].get<double>());
    EXPECT_EQ(std::stod(cells[2]), p["parameters"]["hip_offset"].get<double>());
    EXPECT_EQ(std::stod(cells[3]), p["parameters"]["coship_1"].get<double>());
    EXPECT_EQ(std::stod(cells[4]), p["final_max_abs_multiplier"].get<double>());
    EXPECT_EQ(std::stod(cells[5]), p["final_stability_measure"].get<double>());
    EXPECT_EQ(cells[6], p["status"].get<std::string>());
    EXPECT_EQ(std::stoi(cells[7]), p["evaluations"].get<int>());
  }
  EXPECT_FALSE(std::getline(csv, line));
  EXPECT_THAT(ReadText(dir_ + "/g/g.svg"), HasSubstr("Optimal COT along slope"));
  EXPECT_THAT(ReadText(dir_ + "/g/index.html"), HasSubstr("Optimal COT along slope"));
}

// Along the bound on the multipliers: every value's gait within its bound, the tighter bound
// costing more; a value that cannot be reached is recorded and the next starts from the last
// success.
TEST_F(StudyCli, OptimalGaitsAlongTheBoundKeepEachBoundAndRecordFailures) {
  const std::string file = Write("front.toml", R"(model = "actuated_biped"
[[jobs]]
kind = "optimal_gaits"
name = "f"
vary = ["hip_offset", "coship_1"]
bounds = { hip_offset = [0.008, 0.016], coship_1 = [-0.01, 0.016] }
algorithm = "cobyla"
max_evals = 30
floquet = "exact"
along = {param = "max_multiplier", values = [0.72, 0.3, 0.68]}
)");
  const Output o = Run({"study", file, "--out", "f", "--json"});
  EXPECT_EQ(o.exit_code, 3) << o.err << o.out;  // 0.3 is below the least attainable 0.599
  const Json g = ParseJson(ReadText(dir_ + "/f/f.json"));
  ASSERT_EQ(g["points"].size(), 3u);
  EXPECT_EQ(g["status"], "partial");
  EXPECT_EQ(g["succeeded"], 2);
  const Json& a = g["points"][0];
  const Json& bad = g["points"][1];
  const Json& b = g["points"][2];
  EXPECT_EQ(a["status"], "optimized");
  EXPECT_NE(bad["status"], "optimized");
  EXPECT_NE(bad["status"], "not_improved");
  EXPECT_EQ(b["warm_start"], 0);  // from the last success, not from the failure
  EXPECT_EQ(b["start_parameters"], a["parameters"]);
  for (const Json* p : {&a, &b}) {
    EXPECT_LE((*p)["final_stability_measure"].get<double>(), (*p)["max_multiplier"].get<double>() * (1 + 1e-6));
    EXPECT_LE((*p)["final_max_abs_multiplier"].get<double>(), (*p)["final_stability_measure"].get<double>());
  }
  EXPECT_GT(b["final_objective"].get<double>(), a["final_objective"].get<double>());
  EXPECT_THAT(ReadText(dir_ + "/f/f.svg"), HasSubstr("against the achieved max |mu|"));
}

TEST_F(StudyCli, BadOptimalGaitsJobExitsTwoNamingTheAlongLine) {
  Write("one.toml", Gaits("{param = \"slope\", from = 0, to = 0.004, n = 1}"));
  const Output o = Run({"study", "one.toml"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("one.toml:5: jobs[0].along: needs at least two values"));
  EXPECT_FALSE(Exists(dir_ + "/study-one"));
}
#endif  // HYBRIDGAIT_CLI_PATH

}  // namespace
}  // namespace hybridgait
