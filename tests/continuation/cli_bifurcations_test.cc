// `hybridgait bifurcations`: runs the real binary (HYBRIDGAIT_CLI_PATH) on the simplest walker's
// cascade and on bad input.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_command.h"

namespace {

using ::testing::HasSubstr;
using hybridgait::testing::CommandOutput;
using hybridgait::testing::ReadFileText;
namespace fs = std::filesystem;

class BifurcationsCli : public ::testing::Test {
 protected:
  CommandOutput Exec(const std::string& args) {
    return hybridgait::testing::RunCommand(std::string(HYBRIDGAIT_CLI_PATH) + " " + args,
                                           (dir_ / "stderr").string());
  }
  hybridgait::testing::ScratchDir scratch_{"hybridgait_bifurcations_cli"};
  fs::path dir_{scratch_.path()};
};

TEST_F(BifurcationsCli, WalkerTreeToPeriodTwoWithItsFiles) {
  const fs::path csv = dir_ / "tree.csv", svg = dir_ / "tree.svg", save = dir_ / "tree.json";
  const CommandOutput r = Exec("bifurcations simplest_walker --param slope --to 0.0178 --max-period 2 "
                        "--rtol 1e-10 --atol 1e-12 --json --out " + csv.string() + " --plot " +
                        svg.string() + " --save " + save.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "simplest_walker");
  EXPECT_EQ(j["parameter"], "slope");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["max_period"], 2);
  ASSERT_EQ(j["branches"].size(), 2u);
  const auto& b0 = j["branches"][0];
  EXPECT_EQ(b0["id"], 0);
  EXPECT_TRUE(b0["parent"].is_null());
  EXPECT_TRUE(b0["born_at"].is_null());
  EXPECT_EQ(b0["period"], 1);
  ASSERT_GE(b0["bifurcations"].size(), 1u);
  const auto& pd = b0["bifurcations"][0];
  EXPECT_EQ(pd["type"], "period_doubling");
  EXPECT_NEAR(pd["value"].get<double>(), 0.015088437941, 1e-9);
  EXPECT_EQ(pd["criticality"], "supercritical");
  EXPECT_EQ(pd["children"], nlohmann::json::array({1}));
  EXPECT_EQ(pd["agrees"], true);
  for (int k = 1; k < 2; ++k) {
    const auto& b = j["branches"][static_cast<size_t>(k)];
    EXPECT_EQ(b["parent"], k - 1);
    EXPECT_EQ(b["period"], 1 << k);
    EXPECT_EQ(b["born_at"]["type"], "period_doubling");
    // Points as in the continue document.
    ASSERT_GE(b["points"].size(), 2u);
    for (const char* key : {"value", "state", "unknowns", "multipliers", "stable", "stride_time"}) {
      EXPECT_TRUE(b["points"][0].contains(key)) << key;
    }
  }
  // P2's own doubling is found but not switched at: period 4 > --max-period 2.
  const auto& p2 = j["branches"][1]["bifurcations"];
  ASSERT_GE(p2.size(), 1u);
  EXPECT_EQ(p2[0]["type"], "period_doubling");
  EXPECT_EQ(p2[0]["switched"], false);
  EXPECT_THAT(p2[0]["note"].get<std::string>(), HasSubstr("max_period"));
  // The saved JSON is the printed one; the CSV has a branch column; the SVG one plot.
  EXPECT_EQ(nlohmann::json::parse(ReadFileText(save.string())), j);
  const std::string table = ReadFileText(csv.string());
  EXPECT_EQ(table.rfind("branch,period,index,slope,theta", 0), 0u) << table.substr(0, 80);
  EXPECT_THAT(table, HasSubstr("\n1,2,"));
  const std::string plot = ReadFileText(svg.string());
  EXPECT_EQ(plot.rfind("<svg", 0), 0u);
  EXPECT_THAT(plot, HasSubstr("period_doubling"));
}

TEST_F(BifurcationsCli, BadInputIsOneLineAndExitTwo) {
  for (const std::string args :
       {"bifurcations simplest_walker --param slope --to 0.017 --max-period 1",
        "bifurcations simplest_walker --param slope --to 0.017 --max-depth 0",
        "bifurcations simplest_walker --param nope --to 0.017",
        "bifurcations simplest_walker --param slope --from 0.01 --to 0.01",
        "bifurcations simplest_walker --param slope --to 0.017 --switch-at 0.0125"}) {
    const CommandOutput r = Exec(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  const CommandOutput r = Exec("bifurcations simplest_walker --param slope --to 0.017 --switch-at 0.0125");
  EXPECT_THAT(r.err, HasSubstr("no period doubling or branch point at slope = 0.0125"));
}

}  // namespace
