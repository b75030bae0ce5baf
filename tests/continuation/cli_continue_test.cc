// Smoke tests of `hybridgait continue`: runs the real binary (HYBRIDGAIT_CLI_PATH).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ContinueCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hybridgait_continue_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun Exec(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = std::string(HYBRIDGAIT_CLI_PATH) + " " + args + " >" + out.string() +
                            " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }
  fs::path dir_;
};

TEST_F(ContinueCli, RimlessWheelJsonFollowsTheContract) {
  const CliRun r = Exec("continue rimless_wheel --param slope --to 0.2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "rimless_wheel");
  EXPECT_EQ(j["parameter"], "slope");
  EXPECT_EQ(j["status"], "reached_end");
  ASSERT_GE(j["points"].size(), 2u);
  const auto& first = j["points"][0];
  EXPECT_EQ(first["value"], 0.08);  // the model's default slope
  EXPECT_TRUE(first["state"].contains("dtheta"));
  EXPECT_TRUE(first["stable"].get<bool>());
  EXPECT_NEAR(first["multipliers"][0][0].get<double>(), 0.5, 1e-6);
  EXPECT_GT(first["stride_time"].get<double>(), 0);
  // One value per stride output of the model, stride_time and speed also as keys of their own.
  EXPECT_EQ(j["outputs"], nlohmann::json::array({"stride_time", "step_length", "speed"}));
  EXPECT_EQ(first["outputs"]["stride_time"], first["stride_time"]);
  EXPECT_EQ(first["outputs"]["speed"], first["speed"]);
  EXPECT_NEAR(first["outputs"]["speed"].get<double>() * first["stride_time"].get<double>(),
              first["outputs"]["step_length"].get<double>(), 1e-12);
  EXPECT_EQ(j["points"].back()["value"], 0.2);
  EXPECT_TRUE(j["bifurcations"].empty());
}

TEST_F(ContinueCli, SimplestWalkerWritesCsvPlotAndResumes) {
  const std::string csv = (dir_ / "b.csv").string(), svg = (dir_ / "b.svg").string(),
                    json = (dir_ / "b.json").string();
  const CliRun r = Exec("continue simplest_walker --param slope --from 0.002 --to 0.016 --out " + csv +
                     " --plot " + svg + " --save " + json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("status reached_end"));
  EXPECT_THAT(r.out, HasSubstr("bifurcation: period_doubling at slope = 0.01508"));
  EXPECT_THAT(Slurp(csv), ::testing::StartsWith(
                              "index,slope,theta,dtheta,phi,dphi,stride_time,step_length,speed,"
                              "abs_mu_1,abs_mu_2,stable\n0,0.002,"));
  EXPECT_THAT(Slurp(svg), HasSubstr("PD 0.0150884"));
  const CliRun resumed =
      Exec("continue simplest_walker --param slope --to 0.017 --json --resume " + json);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const nlohmann::json j = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(j["status"], "reached_end");
  EXPECT_EQ(j["points"].back()["value"], 0.017);
  EXPECT_FALSE(j["points"].back()["stable"].get<bool>());
  ASSERT_EQ(j["bifurcations"].size(), 1u);  // kept from the saved branch
}

TEST_F(ContinueCli, LostBranchExitsWithThree) {
  const CliRun r = Exec("continue rimless_wheel --param slope --to 0.01 --json");
  EXPECT_EQ(r.exit_code, 3);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "lost_branch");
  EXPECT_THAT(j["message"].get<std::string>(), HasSubstr("lost the branch"));
}

TEST_F(ContinueCli, BadInputExitsWithTwoAndOneLine) {
  CliRun r = Exec("continue simplest_walker --param slop --to 0.02");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown parameter 'slop' for model simplest_walker"));
  r = Exec("continue simplest_walker --param slope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--to is required"));
  r = Exec("continue simplest_walker --param slope --to nan");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--to"));
  r = Exec("continue simplest_walker --param slope --to 0.02 --out /nonexistent/dir/b.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot write '/nonexistent/dir/b.csv'"));
  r = Exec("continue simplest_walker --param slope --to 0.02 --resume /nonexistent/b.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot read --resume"));
}

}  // namespace
