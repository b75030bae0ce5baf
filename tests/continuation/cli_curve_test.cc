// `hybridgait curve` end to end: the real binary (HYBRIDGAIT_CLI_PATH), its JSON contract, its
// files and its refusals of bad input.
#include <fstream>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_command.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::CommandOutput;
using testing::ScratchDir;

CommandOutput Curve(const ScratchDir& dir, const std::string& args) {
  return testing::RunCommand(std::string(HYBRIDGAIT_CLI_PATH) + " curve " + args,
                             dir.path() + "/stderr");
}

TEST(CurveCli, CompassGaitPeriodDoublingCurveJsonAndFiles) {
  ScratchDir dir("hybridgait_curve_cli");
  const std::string csv = dir.path() + "/c.csv", svg = dir.path() + "/c.svg";
  const CommandOutput r = Curve(dir, "compass_gait --type period_doubling --param mh --to 11 "
                                     "--with slope --near slope=0.0766 --json --out " + csv +
                                     " --plot " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "compass_gait");
  EXPECT_EQ(j["type"], "period_doubling");
  EXPECT_EQ(j["parameter"], "mh");
  EXPECT_EQ(j["second"], "slope");
  EXPECT_EQ(j["status"], "reached_end");
  ASSERT_GE(j["points"].size(), 2u);
  for (const auto& p : j["points"]) {
    ASSERT_TRUE(p["values"].contains("mh"));
    ASSERT_TRUE(p["values"].contains("slope"));
    EXPECT_TRUE(p["state"].contains("theta_st"));
    // A multiplier -1 at every point (the exact Jacobian's, to the corrector's tolerance).
    double nearest = 10;
    for (const auto& mu : p["multipliers"]) {
      nearest = std::min(nearest, std::hypot(mu[0].get<double>() + 1, mu[1].get<double>()));
    }
    EXPECT_LT(nearest, 1e-7);
  }
  EXPECT_EQ(j["points"].back()["values"]["mh"], 11);
  EXPECT_TRUE(j["codim2"].is_array());
  EXPECT_THAT(testing::ReadFileText(csv), StartsWith("index,mh,slope,theta_st"));
  EXPECT_THAT(testing::ReadFileText(svg), HasSubstr("<svg"));
}

// The cusp of the fold curve (a, b) = (-2 x^3, 3 x^2) of cusp_map.toml's map x + a + b x - x^3,
// located at a = b = 0 and written with its state and multiplier in the JSON.
TEST(CurveCli, CuspLocatedInTheJson) {
  ScratchDir dir("hybridgait_curve_cli");
  const CommandOutput r = Curve(dir, std::string(HYBRIDGAIT_CUSP_MAP) +
                                         " --type fold --param a --to 0.25 --with b --near b=0.75"
                                         " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["codim2"].size(), 1u) << r.out;
  const nlohmann::json& c = j["codim2"][0];
  EXPECT_EQ(c["type"], "cusp");
  ASSERT_EQ(c["located"], true) << c.dump();
  EXPECT_NEAR(c["values"]["a"].get<double>(), 0, 1e-8);
  EXPECT_NEAR(c["values"]["b"].get<double>(), 0, 1e-8);
  EXPECT_GT(c["interpolated"]["b"].get<double>(), 1e-6);  // 3 x_k |x_k+1| on the curve
  EXPECT_NEAR(c["state"]["x"].get<double>(), 0, 1e-7);
  ASSERT_EQ(c["multipliers"].size(), 1u);
  EXPECT_NEAR(c["multipliers"][0][0].get<double>(), 1, 1e-9);
  EXPECT_GT(c["iterations"].get<int>(), 0);
}

// The fold-flip of fold_flip_map.toml's fold curve a = -b^2 / 4 (x -> x + a + b x - x^2,
// y -> (x - 3/2) y + x; y's multiplier x - 3/2 = b / 2 - 3/2 is -1 at b = 1), at
// (a, b) = (-1/4, 1), (x, y) = (1/2, 1/4), with the multipliers 1 and -1, in the JSON.
TEST(CurveCli, FoldFlipLocatedInTheJson) {
  ScratchDir dir("hybridgait_curve_cli");
  const CommandOutput r = Curve(dir, std::string(HYBRIDGAIT_FOLD_FLIP_MAP) +
                                         " --type fold --param b --to 1.5 --with a"
                                         " --near a=-0.0625 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached_end");
  for (const auto& p : j["points"]) {
    const double b = p["values"]["b"].get<double>();
    EXPECT_NEAR(p["values"]["a"].get<double>(), -b * b / 4, 1e-9) << "b " << b;
  }
  ASSERT_EQ(j["codim2"].size(), 1u) << r.out;
  const nlohmann::json& c = j["codim2"][0];
  EXPECT_EQ(c["type"], "fold_flip");
  ASSERT_EQ(c["located"], true) << c.dump();
  EXPECT_NEAR(c["values"]["b"].get<double>(), 1, 1e-8);
  EXPECT_NEAR(c["values"]["a"].get<double>(), -0.25, 1e-8);
  EXPECT_NEAR(c["state"]["x"].get<double>(), 0.5, 1e-8);
  EXPECT_NEAR(c["state"]["y"].get<double>(), 0.25, 1e-8);
  ASSERT_EQ(c["multipliers"].size(), 2u);
  std::vector<double> mu;
  for (const auto& m : c["multipliers"]) {
    EXPECT_NEAR(m[1].get<double>(), 0, 1e-9);
    mu.push_back(m[0].get<double>());
  }
  std::sort(mu.begin(), mu.end());
  EXPECT_NEAR(mu[0], -1, 1e-8);
  EXPECT_NEAR(mu[1], 1, 1e-8);
}

TEST(CurveCli, BadInputIsOneLineAndExitTwo) {
  ScratchDir dir("hybridgait_curve_cli");
  const std::string base = "compass_gait --type period_doubling --param mh --to 11 ";
  for (const std::string& args : std::vector<std::string>{
           base + "--with mh", base, base + "--with slope --near mh=0.07",
        "compass_gait --type flip --param mh --to 11 --with slope",
        "compass_gait --type fold --param mh --to 10 --with slope",
        "compass_gait --type fold --param mh --to -1 --with slope",
        base + "--with slop"}) {
    const CommandOutput r = Curve(dir, args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_THAT(r.err, StartsWith("hybridgait curve: error: ")) << args;
  }
}

TEST(CurveCli, NoBifurcationOfTheTypeIsExitThree) {
  ScratchDir dir("hybridgait_curve_cli");
  // The rimless wheel's gaits have a single multiplier cos^2(2 alpha) = 0.5: no fold anywhere.
  const CommandOutput r =
      Curve(dir, "rimless_wheel --type fold --param alpha --to 0.5 --with slope --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "no_start_point");
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr("no fold on the branch in slope"));
}

}  // namespace
}  // namespace hybridgait
