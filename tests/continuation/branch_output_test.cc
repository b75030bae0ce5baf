// Branch output: CSV columns, JSON round trip and resume from the file, SVG content, atomic writes.
#include "hybridgait/results/branch_output.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/branch_plot.h"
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
  // A generic problem has no outputs: no stride_time or speed columns.
  EXPECT_EQ(line, "index,r,x,abs_mu_1,stable");
  size_t rows = 0;
  while (std::getline(ss, line)) {
    const std::vector<std::string> cells = Split(line);
    ASSERT_EQ(cells.size(), 5u) << line;
    const double rv = std::stod(cells[1]);
    EXPECT_EQ(std::stoul(cells[0]), rows);
    EXPECT_NEAR(std::stod(cells[2]), 1 - 1 / rv, 1e-10);
    EXPECT_NEAR(std::stod(cells[3]), std::abs(2 - rv), 1e-8);
    EXPECT_EQ(cells[4], rv < 3 ? "true" : "false");
    ++rows;
  }
  EXPECT_EQ(rows, r.branch.points.size());
}

ContinuationResult LogisticBranchWithOutputs() {
  testing::LogisticMapWithOutputs problem;
  ContinuationOptions o;
  o.target = 3.4;
  o.initial_step = 0.1;
  return Continue(problem, Eigen::VectorXd::Constant(1, 0.6), 2.5, o);
}

TEST(BranchOutput, CsvHasOneColumnPerNamedOutput) {
  const ContinuationResult r = LogisticBranchWithOutputs();
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_EQ(r.branch.output_names, (std::vector<std::string>{"speed", "slope"}));
  std::stringstream ss(BranchToCsv(r.branch));
  std::string line;
  std::getline(ss, line);
  EXPECT_EQ(line, "index,r,x,speed,slope,abs_mu_1,stable");
  size_t rows = 0;
  while (std::getline(ss, line)) {
    const std::vector<std::string> cells = Split(line);
    ASSERT_EQ(cells.size(), 7u) << line;
    const double rv = std::stod(cells[1]);
    EXPECT_NEAR(std::stod(cells[3]), rv - 1, 1e-9);   // r x* = r - 1
    EXPECT_NEAR(std::stod(cells[4]), 2 - rv, 1e-9);   // the map's slope is the multiplier
    EXPECT_NEAR(std::stod(cells[5]), std::abs(2 - rv), 1e-8);
    ++rows;
  }
  EXPECT_EQ(rows, r.branch.points.size());
  // The located bifurcation carries the outputs at its point: slope -1 at r = 3.
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  ASSERT_EQ(r.branch.bifurcations[0].data.outputs.size(), 2);
  EXPECT_NEAR(r.branch.bifurcations[0].data.outputs(1), -1, 1e-7);
}

TEST(BranchOutput, JsonRoundTripKeepsTheOutputs) {
  const ContinuationResult r = LogisticBranchWithOutputs();
  const std::string text = BranchToJson(MakeBranchDocument(r, "logistic"));
  const Json j = Json::parse(text);
  EXPECT_EQ(j["outputs"], Json::array({"speed", "slope"}));
  const Json& q = j["points"][1];
  EXPECT_EQ(q["outputs"]["speed"].get<double>(), r.branch.points[1].data.outputs(0));
  EXPECT_EQ(q["outputs"]["slope"].get<double>(), r.branch.points[1].data.outputs(1));
  // "speed" also as a key of its own (scripts read it there); no stride_time output: null.
  EXPECT_EQ(q["speed"].get<double>(), r.branch.points[1].data.outputs(0));
  EXPECT_TRUE(q["stride_time"].is_null());
  const BranchDocument back = BranchFromJson(text);
  EXPECT_EQ(back.branch.output_names, r.branch.output_names);
  ASSERT_EQ(back.branch.points.size(), r.branch.points.size());
  for (size_t k = 0; k < r.branch.points.size(); ++k) {
    EXPECT_EQ(back.branch.points[k].data.outputs, r.branch.points[k].data.outputs);
  }
  ASSERT_EQ(back.branch.bifurcations.size(), 1u);
  EXPECT_EQ(back.branch.bifurcations[0].data.outputs, r.branch.bifurcations[0].data.outputs);
  // Written again, the document is the same text.
  EXPECT_EQ(BranchToJson(back), text);
}

TEST(BranchOutput, ReadsADocumentWrittenBeforeTheOutputList) {
  // Points with stride_time and speed keys and no "outputs": those two are the outputs.
  const BranchDocument d = BranchFromJson(
      "{\"parameter\": \"slope\", \"points\": [{\"value\": 0.01, \"state\": {\"x\": 0.2}, "
      "\"stride_time\": 3.5, \"speed\": null}]}");
  EXPECT_EQ(d.branch.output_names, (std::vector<std::string>{"stride_time", "speed"}));
  ASSERT_EQ(d.branch.points.size(), 1u);
  ASSERT_EQ(d.branch.points[0].data.outputs.size(), 2);
  EXPECT_EQ(d.branch.points[0].data.outputs(0), 3.5);
  EXPECT_TRUE(std::isnan(d.branch.points[0].data.outputs(1)));
}

TEST(BranchOutput, ResumeMatchesSavedOutputsByName) {
  testing::LogisticMapWithOutputs problem;
  ContinuationOptions o;
  o.target = 2.9;
  o.initial_step = 0.05;
  o.max_points = 3;
  ContinuationResult first = Continue(problem, Eigen::VectorXd::Constant(1, 0.6), 2.5, o);
  ASSERT_EQ(first.status, ContinuationStatus::kMaxPoints);
  // The saved branch names its outputs in another order and lacks "speed".
  Branch saved = first.branch;
  saved.output_names = {"slope", "other"};
  for (BranchPoint& p : saved.points) p.data.outputs = Eigen::Vector2d(p.data.outputs(1), 7.0);
  o.max_points = 100;
  const ContinuationResult second = Resume(problem, saved, o);
  ASSERT_EQ(second.status, ContinuationStatus::kReachedEnd) << second.message;
  EXPECT_EQ(second.branch.output_names, (std::vector<std::string>{"speed", "slope"}));
  for (size_t k = 0; k + 1 < first.branch.points.size(); ++k) {
    const Eigen::VectorXd& v = second.branch.points[k].data.outputs;
    ASSERT_EQ(v.size(), 2);
    EXPECT_TRUE(std::isnan(v(0))) << k;
    EXPECT_EQ(v(1), first.branch.points[k].data.outputs(1)) << k;
  }
  EXPECT_TRUE(second.branch.points.back().data.outputs.allFinite());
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
  EXPECT_TRUE(b.output_names.empty());
  ASSERT_EQ(b.points.size(), a.points.size());
  for (size_t k = 0; k < a.points.size(); ++k) {
    // Bit-for-bit: JSON numbers are written with round-trip precision.
    EXPECT_EQ(b.points[k].parameter, a.points[k].parameter);
    EXPECT_EQ(b.points[k].x, a.points[k].x);
    EXPECT_EQ(b.points[k].tangent, a.points[k].tangent);
    EXPECT_EQ(b.points[k].multipliers, a.points[k].multipliers);
    EXPECT_EQ(b.points[k].stable, a.points[k].stable);
    EXPECT_EQ(b.points[k].arclength, a.points[k].arclength);
    EXPECT_EQ(b.points[k].data.outputs.size(), 0);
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
                  HasSubstr("unknown plot quantity 'theta'; known: x")));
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
