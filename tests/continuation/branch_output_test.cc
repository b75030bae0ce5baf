// Branch output: CSV columns, JSON round trip and resume from the file, SVG content, atomic writes.
#include "hybridgait/io/branch_output.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "test_problems.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;

ContinuationResult LogisticBranch() {
  testing::LogisticMap problem;
  ContinuationOptions o;
  o.target = 3.4;
  o.initial_step = 0.1;
  return Continue(problem, Eigen::VectorXd::Constant(1, 0.6), 2.5, o);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("hybridgait_branch_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(BranchOutput, CsvHasOneRowPerPointWithTheDocumentedColumns) {
  const ContinuationResult r = LogisticBranch();
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  const std::string csv = BranchToCsv(r.branch);
  std::stringstream ss(csv);
  std::string line;
  std::getline(ss, line);
  EXPECT_EQ(line, "index,r,x,stride_time,speed,abs_mu_1,stable");
  size_t rows = 0;
  while (std::getline(ss, line)) {
    const std::vector<std::string> cells = Split(line);
    ASSERT_EQ(cells.size(), 7u) << line;
    const double rv = std::stod(cells[1]);
    EXPECT_EQ(std::stoul(cells[0]), rows);
    EXPECT_NEAR(std::stod(cells[2]), 1 - 1 / rv, 1e-10);
    EXPECT_EQ(cells[3], "");  // no stride time for a map
    EXPECT_EQ(cells[4], "");
    EXPECT_NEAR(std::stod(cells[5]), std::abs(2 - rv), 1e-8);
    EXPECT_EQ(cells[6], rv < 3 ? "true" : "false");
    ++rows;
  }
  EXPECT_EQ(rows, r.branch.points.size());
}

TEST(BranchOutput, JsonRoundTripKeepsTheContractFields) {
  const ContinuationResult r = LogisticBranch();
  const BranchDocument doc = MakeBranchDocument(r, "logistic", {{"a", 1.5}});
  const std::string text = BranchToJson(doc);
  EXPECT_THAT(text, HasSubstr("\"parameter\": \"r\""));
  EXPECT_THAT(text, HasSubstr("\"status\": \"reached_end\""));
  EXPECT_THAT(text, HasSubstr("\"type\": \"period_doubling\""));
  EXPECT_THAT(text, HasSubstr("\"stride_time\": null"));
  const BranchDocument back = BranchFromJson(text);
  EXPECT_EQ(back.model, "logistic");
  EXPECT_EQ(back.status, "reached_end");
  EXPECT_EQ(back.parameters.at("a"), 1.5);
  EXPECT_EQ(back.counters.points, r.counters.points);
  const Branch& a = r.branch;
  const Branch& b = back.branch;
  EXPECT_EQ(b.parameter, "r");
  EXPECT_EQ(b.unknown_names, a.unknown_names);
  EXPECT_EQ(b.state_names, a.state_names);
  ASSERT_EQ(b.points.size(), a.points.size());
  for (size_t k = 0; k < a.points.size(); ++k) {
    // Bit-for-bit: JSON numbers are written with round-trip precision.
    EXPECT_EQ(b.points[k].parameter, a.points[k].parameter);
    EXPECT_EQ(b.points[k].x, a.points[k].x);
    EXPECT_EQ(b.points[k].tangent, a.points[k].tangent);
    EXPECT_EQ(b.points[k].multipliers, a.points[k].multipliers);
    EXPECT_EQ(b.points[k].stable, a.points[k].stable);
    EXPECT_EQ(b.points[k].arclength, a.points[k].arclength);
    EXPECT_TRUE(std::isnan(b.points[k].data.stride_time));
  }
  ASSERT_EQ(b.bifurcations.size(), 1u);
  EXPECT_EQ(b.bifurcations[0].type, BifurcationType::kPeriodDoubling);
  EXPECT_EQ(b.bifurcations[0].parameter, a.bifurcations[0].parameter);
  EXPECT_EQ(b.bifurcations[0].index, a.bifurcations[0].index);
  EXPECT_TRUE(b.bifurcations[0].located);
}

TEST(BranchOutput, ResumeFromTheSavedJsonFile) {
  TempDir dir;
  testing::LogisticMap problem;
  ContinuationOptions o;
  o.target = 3.4;
  o.initial_step = 0.05;
  o.max_points = 5;
  const ContinuationResult first = Continue(problem, Eigen::VectorXd::Constant(1, 0.6), 2.5, o);
  ASSERT_EQ(first.status, ContinuationStatus::kMaxPoints);
  const std::string path = (dir / "branch.json").string();
  WriteBranchJson(path, MakeBranchDocument(first, "logistic"));
  const BranchDocument saved = ReadBranchJson(path);
  o.max_points = 100;
  const ContinuationResult second = Resume(problem, saved.branch, o);
  ASSERT_EQ(second.status, ContinuationStatus::kReachedEnd) << second.message;
  EXPECT_EQ(second.branch.points.back().parameter, 3.4);
  ASSERT_EQ(second.branch.bifurcations.size(), 1u);
  EXPECT_NEAR(second.branch.bifurcations[0].parameter, 3, 1e-8);
  // The saved points are kept as they were; the arclength goes on from the last one.
  for (size_t k = 0; k < first.branch.points.size(); ++k) {
    EXPECT_EQ(second.branch.points[k].parameter, first.branch.points[k].parameter);
    EXPECT_EQ(second.branch.points[k].arclength, first.branch.points[k].arclength);
  }
  for (size_t k = 1; k < second.branch.points.size(); ++k) {
    EXPECT_GT(second.branch.points[k].arclength, second.branch.points[k - 1].arclength);
    EXPECT_GT(second.branch.points[k].parameter, second.branch.points[k - 1].parameter);
  }
}

TEST(BranchOutput, MalformedJsonNamesTheField) {
  EXPECT_THAT([] { BranchFromJson("{not json", "f.json"); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("f.json: not valid JSON")));
  EXPECT_THAT([] { BranchFromJson("{\"points\": []}", "f.json"); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("missing field 'parameter'")));
  EXPECT_THAT(
      [] {
        BranchFromJson("{\"parameter\": \"r\", \"points\": [{\"value\": 1, \"state\": {\"x\": "
                       "\"a\"}}]}",
                       "f.json");
      },
      ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("'points[0].state.x' is not a number")));
  EXPECT_THAT(
      [] {
        BranchFromJson("{\"parameter\": \"r\", \"points\": [], \"bifurcations\": [{\"type\": "
                       "\"hopf\", \"value\": 1, \"index\": 0}]}",
                       "f.json");
      },
      ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("unknown bifurcation type 'hopf'")));
  EXPECT_THAT([] { ReadBranchJson("/nonexistent/dir/b.json"); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("cannot read branch file")));
}

TEST(BranchOutput, SvgShowsStableAndUnstablePartsAndTheBifurcation) {
  const ContinuationResult r = LogisticBranch();
  BranchPlotOptions po;
  po.y = "x";
  const std::string svg = BranchToSvg(r.branch, po);
  EXPECT_THAT(svg, StartsWith("<svg xmlns='http://www.w3.org/2000/svg'"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr("stroke='#1f5fbf'"));                // stable part
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray='6,4'"));          // unstable part
  EXPECT_THAT(svg, HasSubstr("PD 3"));                            // labelled marker
  EXPECT_THAT(svg, HasSubstr("max |multiplier|"));                // second panel
  EXPECT_THAT(svg, HasSubstr("PD: period_doubling"));             // legend
  po.y = "theta";
  EXPECT_THAT([&] { BranchToSvg(r.branch, po); },
              ::testing::ThrowsMessage<UnknownName>(
                  HasSubstr("unknown plot quantity 'theta'; known: stride_time, speed, x")));
  po.y = "";
  po.width = 10;
  EXPECT_THAT([&] { BranchToSvg(r.branch, po); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("width = 10")));
}

TEST(BranchOutput, WritesAtomicallyAndReplacesExistingFiles) {
  TempDir dir;
  const fs::path csv = dir / "b.csv";
  {
    std::ofstream old(csv);
    old << "old contents\n";
  }
  const ContinuationResult r = LogisticBranch();
  WriteBranchCsv(csv.string(), r.branch);
  WriteBranchSvg((dir / "b.svg").string(), r.branch);
  EXPECT_EQ(Slurp(csv), BranchToCsv(r.branch));
  EXPECT_EQ(Slurp(dir / "b.svg"), BranchToSvg(r.branch));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 2);
  EXPECT_THAT([&] { WriteBranchCsv((dir / "no/such/dir/b.csv").string(), r.branch); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  HasSubstr("cannot write '" + (dir / "no/such/dir/b.csv").string() + "'")));
}

}  // namespace
}  // namespace hybridgait
