// Plugins: the example plugin (examples/plugin_model/plugin_walker.cc) loaded into a registry and
// simulated against its built-in twin; every refusal of the loader, one line each; the registry
// under concurrent registration; and the command line's --plugin, HYBRIDGAIT_PLUGIN_PATH and a
// study's plugins.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/study/study.h"
#include "hybridgait/sim/simulator.h"
#include "run_command.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::ThrowsMessage;
using testing::ScratchDir;

const std::string kPlugin = HYBRIDGAIT_TEST_PLUGIN;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(Plugin, RegistersItsModelWithItsDrawingAndWalksAsTheBuiltInTwin) {
  ModelRegistry registry;
  const LoadedPlugin loaded = LoadPlugin(kPlugin, &registry);
  EXPECT_EQ(loaded.name, "plugin_walker");
  EXPECT_EQ(loaded.models, std::vector<std::string>{"plugin_walker"});
  EXPECT_EQ(registry.Names(), std::vector<std::string>{"plugin_walker"});
  EXPECT_THAT(registry.Origin("plugin_walker"), HasSubstr("plugin '" + kPlugin + "'"));
  const std::unique_ptr<HybridModel> plugin = registry.Create("plugin_walker");
  const std::unique_ptr<HybridModel> builtin = BuiltinModels().Create("simplest_walker");
  ASSERT_EQ(plugin->ny(), builtin->ny());
  // The same equations: four strides from the default state agree to rounding.
  const Eigen::VectorXd y0 = builtin->DefaultContinuousState();
  EXPECT_LT((plugin->DefaultContinuousState() - y0).cwiseAbs().maxCoeff(), 1e-15);
  Simulator a(*plugin), b(*builtin);
  const SimulationResult ra = a.Simulate(y0, Eigen::VectorXd(0), builtin->DefaultParameters(), 4);
  const SimulationResult rb = b.Simulate(y0, Eigen::VectorXd(0), builtin->DefaultParameters(), 4);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << " / " << rb.message;
  ASSERT_EQ(ra.events.size(), 4u);
  EXPECT_NEAR(ra.t_final, rb.t_final, 1e-12);
  EXPECT_LT((ra.y_final - rb.y_final).cwiseAbs().maxCoeff(), 1e-12);
  // Its drawing is the registry's, as `animate` finds it.
  const ModelDrawing* drawing = registry.Drawing("plugin_walker");
  ASSERT_NE(drawing, nullptr);
  const Figure f = drawing->draw(y0.data(), nullptr, builtin->DefaultParameters().data());
  EXPECT_EQ(f.parts.size(), 5u);
  EXPECT_NEAR(f.focus.norm(), 1.0, 1e-15);  // the hip, one leg length from the stance foot
  EXPECT_EQ(registry.DrawnNames(), std::vector<std::string>{"plugin_walker"});
}

TEST(Plugin, LoadingTheSameFileAgainDoesNothing) {
  ModelRegistry registry;
  LoadPlugin(kPlugin, &registry);
  const LoadedPlugin again = LoadPlugin(kPlugin, &registry);
  EXPECT_EQ(again.models, std::vector<std::string>{"plugin_walker"});
  EXPECT_EQ(registry.Names().size(), 1u);
}

TEST(Plugin, ANameAlreadyTakenRefusesTheWholePlugin) {
  ScratchDir scratch("hybridgait_plugin_test");
  ModelRegistry registry;
  LoadPlugin(kPlugin, &registry);
  // A copy of the plugin under another file name: a second plugin with the same model.
  const std::string copy = scratch.path() + "/copy.so";
  std::filesystem::copy_file(kPlugin, copy);
  EXPECT_THAT([&] { LoadPlugin(copy, &registry); },
              ThrowsMessage<InvalidArgument>(MatchesRegex(
                  "cannot load plugin '.*/copy.so': model 'plugin_walker' \\(from plugin "
                  "'.*/copy.so'\\) is already registered by plugin '.*plugin_walker.so'; give the "
                  "model another name or load only one of the two")));
  EXPECT_EQ(registry.Names().size(), 1u);
  ModelRegistry with_builtin;
  with_builtin.Register("plugin_walker", [] { return BuiltinModels().Create("simplest_walker"); });
  EXPECT_THAT([&] { LoadPlugin(kPlugin, &with_builtin); },
              ThrowsMessage<InvalidArgument>(HasSubstr("is already registered as a built-in model")));
}

TEST(Plugin, EveryRefusalIsOneLineNamingTheFileAndTheFix) {
  ScratchDir scratch("hybridgait_plugin_test");
  ModelRegistry registry;
  const auto refused = [&](const std::string& path, const std::string& pattern) {
    SCOPED_TRACE(path);
    try {
      LoadPlugin(path, &registry, "here");
      ADD_FAILURE() << "loaded";
    } catch (const InvalidArgument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_THAT(what, MatchesRegex("here: cannot load plugin '" + path + "': " + pattern)) << what;
    }
  };
  refused(scratch.path() + "/missing.so", "it does not exist; give the path of a plugin's .so .*");
  refused(scratch.path(), "it is a directory; give the path of a plugin's .so file");
  refused("", "the path is empty; .*");
  WriteText(scratch.path() + "/text.so", "not a library\n");
  refused(scratch.path() + "/text.so",
          "it is not a shared library that can be loaded \\(.*\\); build it with "
          "hybridgait_add_model\\(\\) against this installation .*");
  refused(HYBRIDGAIT_TEST_NOT_A_PLUGIN,
          "it is not a hybridgait plugin: it has no entry point hybridgait_plugin_v1; define one "
          "with HYBRIDGAIT_PLUGIN.*");
  EXPECT_TRUE(registry.Names().empty());
}

TEST(Plugin, PathListsTakeFilesAndTheSharedLibrariesOfDirectories) {
  ScratchDir scratch("hybridgait_plugin_test");
  const std::string dir = scratch.path();
  for (const char* name : {"b.so", "a.so", "notes.txt"}) WriteText(dir + "/" + name, "");
  EXPECT_EQ(PluginPathFiles(":" + dir + "::" + kPlugin + ":", "LIST"),
            (std::vector<std::string>{dir + "/a.so", dir + "/b.so", kPlugin}));
  EXPECT_THAT([&] { PluginPathFiles(dir + "/none.so", "LIST"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("LIST: '" + dir + "/none.so' does not exist")));
}

TEST(Registry, RegistersAllOrNone) {
  ModelRegistry registry;
  RegisterBuiltinModels(&registry);
  const auto walker = [] { return BuiltinModels().Create("simplest_walker"); };
  const std::vector<std::string> before = registry.Names();
  EXPECT_THAT([&] {
    registry.RegisterAll({{"new_one", walker, {}, "here"}, {"rimless_wheel", walker, {}, "here"}});
  }, ThrowsMessage<InvalidArgument>(HasSubstr("model 'rimless_wheel' (from here) is already "
                                              "registered as a built-in model")));
  EXPECT_THAT([&] {
    registry.RegisterAll({{"twin", walker, {}, "here"}, {"twin", walker, {}, "here"}});
  }, ThrowsMessage<InvalidArgument>(HasSubstr("model 'twin' (from here) is registered twice")));
  EXPECT_EQ(registry.Names(), before);
  EXPECT_EQ(registry.Origin("rimless_wheel"), "");
  EXPECT_THAT([&] { registry.Origin("nothing"); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown model 'nothing'; known: actuated_biped")));
}

TEST(Registry, RegistersAndCreatesFromManyThreadsAtOnce) {
  ModelRegistry registry;
  RegisterBuiltinModels(&registry);
  const size_t builtin = registry.Names().size();
  std::atomic<int> made{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 25; ++k) {
        registry.Register("m" + std::to_string(t) + "_" + std::to_string(k),
                          [] { return BuiltinModels().Create("simplest_walker"); });
        if (registry.Create("simplest_walker")) ++made;
        EXPECT_GE(registry.Names().size(), builtin);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(registry.Names().size(), builtin + 100);
  EXPECT_EQ(made.load(), 100);
  EXPECT_NE(registry.Drawing("simplest_walker"), nullptr);  // built-ins keep their drawings
  EXPECT_EQ(registry.Drawing("m0_0"), nullptr);
}

TEST(PluginStudy, PluginsAreReadRelativeToTheStudyFile) {
  const Study s = ParseStudy(
      "model = \"plugin_walker\"\nplugins = [\"build/a.so\", \"/abs/b.so\"]\n"
      "[[jobs]]\nkind = \"simulate\"\n",
      "dir/sub/s.toml");
  ASSERT_EQ(s.plugins.size(), 2u);
  EXPECT_EQ(s.plugins[0].path, "dir/sub/build/a.so");
  EXPECT_EQ(s.plugins[0].where, "dir/sub/s.toml:2: plugins[0]");
  EXPECT_EQ(s.plugins[1].path, "/abs/b.so");
  const auto bad = [](const std::string& plugins, const std::string& message) {
    EXPECT_THAT([&] { ParseStudy("model = \"m\"\nplugins = " + plugins + "\n[[jobs]]\nkind = "
                                 "\"simulate\"\n", "s.toml"); },
                ThrowsMessage<InvalidArgument>(HasSubstr(message)));
  };
  bad("\"a.so\"", "s.toml:2: plugins: must be an array of names, got a string");
  bad("[1]", "s.toml:2: plugins[0]: must be a name (a string), got an integer");
  bad("[\"a.so\", \"a.so\"]", "plugin 'a.so' is named twice");
  bad("[]", "plugins: must name at least one plugin");
  bad("[\"\"]", "s.toml:2: plugins[0]: empty path");
}

#ifdef HYBRIDGAIT_CLI_PATH
testing::CommandOutput Cli(const std::string& args, const std::string& env = "") {
  return testing::RunCommand(env + " " + testing::ShellQuote(HYBRIDGAIT_CLI_PATH) + " " + args,
                             "/tmp/hybridgait_plugin_test." + std::to_string(::getpid()) + ".err");
}

void ExpectSameCycle(const std::string& plugin_json, const std::string& builtin_json) {
  const nlohmann::json a = nlohmann::json::parse(plugin_json), b = nlohmann::json::parse(builtin_json);
  ASSERT_TRUE(a["converged"].get<bool>());
  for (const char* s : {"theta", "dtheta", "phi", "dphi"}) {
    EXPECT_NEAR(a["state"][s].get<double>(), b["state"][s].get<double>(), 1e-10) << s;
  }
  EXPECT_NEAR(a["stride_time"].get<double>(), b["stride_time"].get<double>(), 1e-10);
  ASSERT_EQ(a["floquet"]["multipliers"].size(), b["floquet"]["multipliers"].size());
  for (size_t k = 0; k < a["floquet"]["multipliers"].size(); ++k) {
    for (size_t c = 0; c < 2; ++c) {
      EXPECT_NEAR(a["floquet"]["multipliers"][k][c].get<double>(),
                  b["floquet"]["multipliers"][k][c].get<double>(), 1e-10);
    }
  }
}

TEST(PluginCli, FindsTheCycleOfThePluginModelAsOfItsTwin) {
  const std::string init = " --init theta=0.1939 --init dtheta=-0.2039 --floquet exact --json";
  const auto builtin = Cli("find-cycle simplest_walker" + init);
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  const auto flag = Cli("find-cycle plugin_walker --plugin " + testing::ShellQuote(kPlugin) + init);
  ASSERT_EQ(flag.exit_code, 0) << flag.err;
  ExpectSameCycle(flag.out, builtin.out);
  const auto path = Cli("find-cycle plugin_walker" + init,
                        "HYBRIDGAIT_PLUGIN_PATH=" + testing::ShellQuote("/nonexistent-is-not-here:" + kPlugin));
  EXPECT_EQ(path.exit_code, 2);  // an entry that does not exist is an error, not skipped
  EXPECT_THAT(path.err, HasSubstr("HYBRIDGAIT_PLUGIN_PATH: '/nonexistent-is-not-here' does not exist"));
  ScratchDir scratch("hybridgait_plugin_test");
  std::filesystem::copy_file(kPlugin, scratch.path() + "/walker.so");
  WriteText(scratch.path() + "/notes.txt", "not a plugin, not a .so: passed over\n");
  const auto listed = Cli("models plugin_walker --json",
                          "HYBRIDGAIT_PLUGIN_PATH=" + testing::ShellQuote(scratch.path()));
  ASSERT_EQ(listed.exit_code, 0) << listed.err;  // a directory: its .so files
  EXPECT_THAT(listed.out, HasSubstr("\"origin\": \"plugin '" + scratch.path() + "/walker.so'\""));
  // Every .so file of a directory is loaded: one that is not a plugin is refused.
  std::filesystem::copy_file(HYBRIDGAIT_TEST_NOT_A_PLUGIN, scratch.path() + "/other.so");
  const auto refused = Cli("models", "HYBRIDGAIT_PLUGIN_PATH=" + testing::ShellQuote(scratch.path()));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("HYBRIDGAIT_PLUGIN_PATH: cannot load plugin '" +
                                     scratch.path() + "/other.so': it is not a hybridgait plugin"));
}

TEST(PluginCli, AStudyLoadsItsPluginsRelativeToItsFile) {
  ScratchDir scratch("hybridgait_plugin_test");
  std::filesystem::create_directory(scratch.path() + "/plugins");
  std::filesystem::copy_file(kPlugin, scratch.path() + "/plugins/walker.so");
  std::filesystem::create_directory(scratch.path() + "/studies");
  WriteText(scratch.path() + "/studies/walk.toml",
            "model = \"plugin_walker\"\nplugins = [\"../plugins/walker.so\"]\n"
            "[init]\ntheta = 0.1939\ndtheta = -0.2039\n"
            "[[jobs]]\nkind = \"find_cycle\"\nfloquet = \"exact\"\n");
  const auto r = Cli("study " + scratch.path() + "/studies/walk.toml --out " + scratch.path() +
                     "/out --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto builtin = Cli("find-cycle simplest_walker --init theta=0.1939 --init dtheta=-0.2039 "
                           "--floquet exact --json");
  ExpectSameCycle(testing::ReadFileText(scratch.path() + "/out/find_cycle.json"), builtin.out);
  // The report animates the plugin model's cycle with the plugin's drawing.
  EXPECT_THAT(testing::ReadFileText(scratch.path() + "/out/index.html"), HasSubstr("<svg"));
  WriteText(scratch.path() + "/studies/bad.toml",
            "model = \"plugin_walker\"\nplugins = [\"walker.so\"]\n[[jobs]]\nkind = \"simulate\"\n");
  const auto bad = Cli("study " + scratch.path() + "/studies/bad.toml --out " + scratch.path() + "/o2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, MatchesRegex("hybridgait study: error: .*/studies/bad.toml:2: plugins\\[0\\]: "
                                    "cannot load plugin '.*/studies/walker.so': it does not exist; .*\n"));
  EXPECT_FALSE(std::filesystem::exists(scratch.path() + "/o2"));
}

TEST(PluginCli, BadPluginsAreExitTwoWithOneLine) {
  const auto missing = Cli("find-cycle plugin_walker --plugin /nonexistent/x.so");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, MatchesRegex("hybridgait find-cycle: error: --plugin: cannot load plugin "
                                        "'/nonexistent/x.so': it does not exist; [^\n]*\n"));
  const auto none = Cli("simulate plugin_walker --plugin " +
                        testing::ShellQuote(HYBRIDGAIT_TEST_NOT_A_PLUGIN));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("no entry point hybridgait_plugin_v1"));
  const auto unknown = Cli("find-cycle plugin_walker");  // no plugin: an unknown model
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown model 'plugin_walker'"));
  ScratchDir scratch("hybridgait_plugin_test");
  const auto svg = Cli("animate plugin_walker --plugin " + testing::ShellQuote(kPlugin) +
                       " --strides 1 --out " + scratch.path() + "/walk.svg");
  EXPECT_EQ(svg.exit_code, 0) << svg.err;  // the plugin's drawing
  const auto twice = Cli("models --plugin " + testing::ShellQuote(kPlugin) + " --plugin " +
                         testing::ShellQuote(kPlugin) + " --json");
  EXPECT_EQ(twice.exit_code, 0) << twice.err;  // the same file twice is loaded once
}
#endif

}  // namespace
}  // namespace hybridgait
