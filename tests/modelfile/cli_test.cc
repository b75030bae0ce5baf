// Model files through the command line: `find-cycle FILE.toml` gives the built-in twin's cycle and
// exact multipliers, a study names its model file relative to itself, `models FILE.toml` lists it,
// and a bad file is exit 2 with one line FILE:LINE: key ... and nothing written.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_command.h"

namespace {

using hybridgait::testing::CommandOutput;
using hybridgait::testing::RunCommand;
using hybridgait::testing::ScratchDir;
using hybridgait::testing::ShellQuote;
using Json = nlohmann::json;

const std::string kCli = HYBRIDGAIT_CLI_PATH;
const std::string kFiles = std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/";

CommandOutput Cli(const ScratchDir& dir, const std::string& args) {
  return RunCommand("cd " + ShellQuote(dir.path()) + " && " + ShellQuote(kCli) + " " + args,
                    dir.path() + "/.stderr");
}

void ExpectSameCycle(const Json& a, const Json& b, double tol) {
  ASSERT_TRUE(a["converged"].get<bool>() && b["converged"].get<bool>());
  for (auto it = a["state"].begin(); it != a["state"].end(); ++it) {
    EXPECT_NEAR(it.value().get<double>(), b["state"][it.key()].get<double>(), tol) << it.key();
  }
  EXPECT_NEAR(a["stride_time"].get<double>(), b["stride_time"].get<double>(), tol);
  const Json& ma = a["floquet"]["multipliers"];
  const Json& mb = b["floquet"]["multipliers"];
  ASSERT_EQ(ma.size(), mb.size());
  EXPECT_NEAR(a["floquet"]["max_abs"].get<double>(), b["floquet"]["max_abs"].get<double>(), tol);
  EXPECT_EQ(a["floquet"]["stable"], b["floquet"]["stable"]);
}

TEST(ModelFileCli, FindCycleOfTheFileTwinMatchesTheBuiltin) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const CommandOutput builtin = Cli(dir, "find-cycle compass_gait --floquet exact --json");
  const CommandOutput file =
      Cli(dir, "find-cycle " + ShellQuote(kFiles + "compass_gait.toml") + " --floquet exact --json");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  ASSERT_EQ(file.exit_code, 0) << file.err;
  ExpectSameCycle(Json::parse(builtin.out), Json::parse(file.out), 1e-10);
  EXPECT_EQ(Json::parse(file.out)["model"], "compass_gait_file");
}

// The bounding quadruped's gait rounded to 6 digits: a search from the default state takes about
// 140 strides, from here a few Newton steps.
const char* kQuadrupedNear =
    " --init dx=0.734229 --init y=1.174358 --init dy=0.007203 --init phi=0.000928"
    " --init dphi=0.174403 --init alphaF=-0.359717 --init dalphaF=0.600941 --init lF=1.064852"
    " --init dlF=-0.370348 --init alphaB=0.084776 --init dalphaB=0.996112 --init lB=0.969425"
    " --init dlB=-0.068375";

// The built-in's gait found by the CLI; the file twin started there, through the CLI and a study
// (its own search from near the gait is in twin_test.cc): converged after one Newton step with the
// same state, exact multipliers (CLI) and event times. An excitation coefficient is set by name for all three (the
// file declares the built-in's names). COT to the work integral's integration error (about 1e-8).
TEST(ModelFileCli, QuadrupedFileTwinMatchesTheBuiltin) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const std::string args = " --floquet exact --set sinalphaF_1=0.12 --json";
  const CommandOutput builtin = Cli(dir, "find-cycle bounding_quadruped" + args + kQuadrupedNear);
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  const Json a = Json::parse(builtin.out);
  std::string flags, table;
  for (auto it = a["state"].begin(); it != a["state"].end(); ++it) {
    char v[64];
    std::snprintf(v, sizeof v, "%.17g", it.value().get<double>());
    flags += " --init " + it.key() + "=" + v;
    table += it.key() + " = " + v + "\n";
  }
  const CommandOutput file =
      Cli(dir, "find-cycle " + ShellQuote(kFiles + "bounding_quadruped.toml") + args + flags);
  ASSERT_EQ(file.exit_code, 0) << file.err;
  std::filesystem::copy_file(kFiles + "bounding_quadruped.toml", dir.path() + "/quad.toml");
  std::ofstream(dir.path() + "/s.toml")
      << "model = \"quad.toml\"\n[init]\n" << table << "[set]\nsinalphaF_1 = 0.12\n"
      << "[[jobs]]\nkind = \"find_cycle\"\nname = \"cycle\"\nfloquet = \"none\"\n";
  const CommandOutput study = Cli(dir, "study s.toml --out out -q");
  ASSERT_EQ(study.exit_code, 0) << study.err << study.out;
  std::ifstream in(dir.path() + "/out/cycle.json");
  ASSERT_TRUE(in.is_open());
  const Json b = Json::parse(file.out), c = Json::parse(in);
  ExpectSameCycle(a, b, 1e-10);
  ASSERT_TRUE(c["converged"].get<bool>());  // the study: no multipliers (the run above has them)
  for (auto it = a["state"].begin(); it != a["state"].end(); ++it) {
    EXPECT_NEAR(it.value().get<double>(), c["state"][it.key()].get<double>(), 1e-10) << it.key();
  }
  for (const Json& r : {b, c}) {
    EXPECT_EQ(r["model"], "bounding_quadruped_file");
    EXPECT_NEAR(a["outputs"]["COT"].get<double>(), r["outputs"]["COT"].get<double>(), 1e-8);
    ASSERT_EQ(a["events"].size(), r["events"].size());
    for (size_t k = 0; k < a["events"].size(); ++k) {
      EXPECT_EQ(a["events"][k]["name"], r["events"][k]["name"]) << k;
      EXPECT_NEAR(a["events"][k]["time"].get<double>(), r["events"][k]["time"].get<double>(), 1e-10) << k;
    }
  }
}

TEST(ModelFileCli, MissingFileIsExitTwoSayingWhy) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const CommandOutput o = Cli(dir, "find-cycle nowhere.toml --json");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("nowhere.toml: cannot read the model file: it does not exist; give the path"),
            std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("key ''"), std::string::npos) << o.err;
}

TEST(ModelFileCli, StudyModelIsRelativeToTheStudyFile) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  std::filesystem::create_directories(dir.path() + "/walkers");
  std::filesystem::create_directories(dir.path() + "/studies");
  std::filesystem::copy_file(kFiles + "compass_gait.toml", dir.path() + "/walkers/cg.toml");
  std::ofstream(dir.path() + "/studies/cg.toml")
      << "model = \"../walkers/cg.toml\"\n[[jobs]]\nkind = \"find_cycle\"\nname = \"cycle\"\n"
         "floquet = \"exact\"\n";
  // Run from another folder: the path is resolved against the study file, not the working folder.
  const CommandOutput study = Cli(dir, "study studies/cg.toml --out out -q");
  ASSERT_EQ(study.exit_code, 0) << study.err << study.out;
  const CommandOutput builtin = Cli(dir, "find-cycle compass_gait --floquet exact --json");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  std::ifstream in(dir.path() + "/out/cycle.json");
  ASSERT_TRUE(in.is_open());
  ExpectSameCycle(Json::parse(in), Json::parse(builtin.out), 1e-10);
}

// studies/slip_running.toml in full (about 10 s): the SLIP runner's self-stable interval of the
// angle of attack, bounded above by a period doubling (multiplier -1) and below by the fold where
// the family ends (multiplier approaching +1).
TEST(ModelFileCli, SlipStudyLocatesTheSelfStableInterval) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const CommandOutput o = Cli(dir, "study " + ShellQuote(std::string(HYBRIDGAIT_SOURCE_DIR) +
                                                         "/studies/slip_running.toml") + " --out s -q");
  ASSERT_EQ(o.exit_code, 0) << o.err << o.out;
  const auto read = [&](const std::string& f) {
    std::ifstream in(dir.path() + "/s/" + f);
    return Json::parse(in);
  };
  const Json cycle = read("cycle.json"), steeper = read("steeper.json"), flatter = read("flatter.json");
  EXPECT_TRUE(cycle["floquet"]["stable"].get<bool>());
  ASSERT_EQ(steeper["bifurcations"].size(), 1u);
  const Json& pd = steeper["bifurcations"][0];
  EXPECT_EQ(pd["type"], "period_doubling");
  EXPECT_NEAR(pd["value"].get<double>(), 68.8536, 1e-3);
  EXPECT_NEAR(pd["multipliers"][0][0].get<double>(), -1.0, 1e-6);
  const Json& low = flatter["points"].back();
  EXPECT_NEAR(low["value"].get<double>(), 66.31, 1e-9);
  EXPECT_TRUE(low["stable"].get<bool>());
  EXPECT_GT(low["multipliers"][0][0].get<double>(), 0.95);  // the fold's +1 just below
  // Every branch point between the ends is stable on the flatter side of the period doubling.
  for (const Json& p : flatter["points"]) EXPECT_TRUE(p["stable"].get<bool>()) << p["value"];
}

TEST(ModelFileCli, ModelsListsAFile) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const CommandOutput o = Cli(dir, "models " + ShellQuote(kFiles + "slip_runner.toml") + " --json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Json j = Json::parse(o.out);
  ASSERT_EQ(j["models"].size(), 1u);
  EXPECT_EQ(j["models"][0]["name"], "slip_runner");
}

TEST(ModelFileCli, BadFileIsExitTwoWithOneLineAndNothingWritten) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  std::ofstream(dir.path() + "/bad.toml")
      << "[model]\ngravity = [\"0\", \"-g\"]\n[[coordinates]]\nname = \"q\"\n";
  std::ofstream(dir.path() + "/s.toml")
      << "model = \"bad.toml\"\n[[jobs]]\nkind = \"find_cycle\"\n";
  for (const std::string args : {"find-cycle bad.toml --json", "simulate bad.toml --out x.csv",
                                 "study s.toml --out res", "models bad.toml"}) {
    const CommandOutput o = Cli(dir, args);
    EXPECT_EQ(o.exit_code, 2) << args << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << args << ": " << o.err;
    EXPECT_NE(o.err.find("bad.toml:2: key 'model.gravity[1]': unknown name 'g'"), std::string::npos)
        << args << ": " << o.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/x.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/res"));
}

TEST(ModelFileCli, SingularMassMatrixAtRunTimeIsExitThreeWithTheState) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  // x = q^3: the mass matrix 9 m q^4 vanishes at q = 0, which gravity drives the body to.
  std::ofstream(dir.path() + "/cubic.toml")
      << "[model]\ngravity = [\"-1\", \"0\"]\n[[coordinates]]\nname = \"q\"\ndefault = 1.0\n"
         "[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"q^3\", \"0\"]\n"
         "[[events]]\nname = \"cross\"\nguard = \"q + 5\"\ndirection = \"falling\"\n"
         "ends_stride = true\n";
  const CommandOutput o = Cli(dir, "simulate cubic.toml --json");
  EXPECT_EQ(o.exit_code, 3) << o.err << o.out;
  const Json j = Json::parse(o.out);
  EXPECT_EQ(j["status"], "non_finite_state");
  EXPECT_TRUE(j["final_state"].contains("q"));  // the state where it stopped
}


// `animate FILE.toml` draws the [drawing] section: the compass gait's file twins draw as many
// links, feet and bodies in every frame as the built-in's hand-written drawing.
TEST(ModelFileCli, AnimateDrawsTheDrawingSection) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const auto count = [&](const std::string& file, const std::string& what) {
    std::ifstream in(dir.path() + "/" + file);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string svg = text.str();
    size_t n = 0;
    for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  const CommandOutput builtin = Cli(dir, "animate compass_gait --strides 1 --fps 10 --out builtin.svg");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  for (const char* name : {"compass_gait", "compass_gait_tree"}) {
    const std::string out = std::string(name) + ".svg";
    const CommandOutput o = Cli(dir, "animate " + ShellQuote(kFiles + name + ".toml") + " --strides 1 --fps 10 --out " + out);
    ASSERT_EQ(o.exit_code, 0) << name << ": " << o.err;
    for (const char* element : {"<circle", "<polyline", "<line"}) {
      EXPECT_EQ(count(out, element), count("builtin.svg", element)) << name << " " << element;
    }
    EXPECT_GT(count(out, "<circle"), 0u) << name;
  }
  // A model file without a drawing section: exit 2 naming the fix, nothing written.
  std::ofstream(dir.path() + "/plain.toml")
      << "[model]\ngravity = [\"0\", \"-1\"]\n[[coordinates]]\nname = \"q\"\ndefault = 1.0\n"
         "[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"q\", \"0\"]\n"
         "[[events]]\nname = \"cross\"\nguard = \"q + 5\"\ndirection = \"falling\"\nends_stride = true\n";
  const CommandOutput plain = Cli(dir, "animate plain.toml --out plain.svg");
  EXPECT_EQ(plain.exit_code, 2) << plain.err;
  EXPECT_NE(plain.err.find("[drawing] section"), std::string::npos) << plain.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/plain.svg"));
}

// [[conditions]] are checked where parameters are set: exit 2 naming the condition and its fix.
TEST(ModelFileCli, ParameterConditionIsExitTwoNamingIt) {
  const ScratchDir dir("hybridgait_modelfile_cli");
  const CommandOutput o = Cli(dir, "find-cycle " + ShellQuote(kFiles + "passive_biped.toml") + " --set rFoot=1.5 --json");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_NE(o.err.find("condition 'foot_within_leg' (rFoot <= l_0) at l_0 = 1, rFoot = 1.5; use 0 <= rFoot <= l_0"),
            std::string::npos) << o.err;
}

#ifdef HYBRIDGAIT_EMIT_CPP_PATH
// hybridgait-emit-cpp: a good file gives DIR/<stem>.cc with the entry point and the file's text; a
// bad file, a missing --out or an unknown argument is exit 2 with one line, and nothing is written.
TEST(ModelFileCli, EmitCppWritesThePluginSourceOrOneLine) {
  const ScratchDir dir("hybridgait_emit_cpp");
  const auto emit = [&](const std::string& args) {
    return RunCommand("cd " + ShellQuote(dir.path()) + " && " + ShellQuote(HYBRIDGAIT_EMIT_CPP_PATH) +
                          " " + args, dir.path() + "/.stderr");
  };
  const CommandOutput ok = emit(ShellQuote(kFiles + "compass_gait.toml") + " --out out --name walker");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  std::ifstream in(dir.path() + "/out/compass_gait.cc");
  std::stringstream source;
  source << in.rdbuf();
  EXPECT_NE(source.str().find("HYBRIDGAIT_PLUGIN(\"walker\", RegisterModels)"), std::string::npos);
  EXPECT_NE(source.str().find("name = \"compass_gait_file\""), std::string::npos);  // the text
  EXPECT_NE(source.str().find("&Program0<Jet>"), std::string::npos);  // the flow's Jet path
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/out/compass_gait.cc.partial"));

  {
    std::ofstream bad(dir.path() + "/bad.toml");
    bad << "[model]\nname = \"bad\"\ngravity = [\"0\", \"-g\"]\n";
  }
  for (const std::string& args : {std::string("bad.toml --out bad_out"), std::string("bad.toml"),
                                  std::string("bad.toml --out bad_out --frobnicate")}) {
    const CommandOutput r = emit(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("hybridgait-emit-cpp: ", 0), 0u) << r.err;
  }
  EXPECT_NE(emit("bad.toml --out bad_out").err.find("bad.toml:"), std::string::npos);  // FILE:LINE
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/bad_out/bad.cc"));
}
#endif

}  // namespace
