// Unit tests of lib/text: strict number and NAME=VALUE parsing, CSV, JSON, atomic file writing.
#include <dirent.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/model_impl.h"
#include "hybridgait/text/assignments.h"
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/text/csv.h"
#include "hybridgait/text/json.h"

namespace hybridgait {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

// ---------------------------------------------------------------- numbers

TEST(ParseFiniteNumber, AcceptsDecimalNumbers) {
  EXPECT_EQ(ParseFiniteNumber("0.02", "--set slope"), 0.02);
  EXPECT_EQ(ParseFiniteNumber("-1e-3", "x"), -1e-3);
  EXPECT_EQ(ParseFiniteNumber("+5", "x"), 5.0);
  EXPECT_EQ(ParseFiniteNumber(".5", "x"), 0.5);
  EXPECT_EQ(ParseFiniteNumber("1E3", "x"), 1000.0);
  EXPECT_EQ(ParseFiniteNumber("0.1", "x"), 0.1);  // correctly rounded, as strtod
}

TEST(ParseFiniteNumber, RejectsAnythingElseNamingValueAndFix) {
  EXPECT_THAT([] { ParseFiniteNumber("0.02x", "--set slope"); },
              ThrowsMessage<InvalidArgument>(
                  AllOf(HasSubstr("invalid value '0.02x' for --set slope: not a number"),
                        HasSubstr("give a finite decimal number such as 0.02"))));
  EXPECT_THAT([] { ParseFiniteNumber("nan", "--rtol", "1e-10"); },
              ThrowsMessage<InvalidArgument>(
                  AllOf(HasSubstr("'nan' for --rtol: not finite"), HasSubstr("such as 1e-10"))));
  for (const char* bad : {"", "abc", "inf", "-inf", "infinity", "NaN", " 1", "1 ", "++1", "+-1",
                          "0x10", "1e", "1,5", "--1", "+", "-", "1e999", "1\n"}) {
    EXPECT_THROW(ParseFiniteNumber(bad, "x"), InvalidArgument) << "'" << bad << "'";
  }
  EXPECT_THAT([] { ParseFiniteNumber("1e999", "x"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("out of the range of double")));
  // A line break in the user's text must not break the one-line message.
  EXPECT_THAT([] { ParseFiniteNumber("1\n2", "x"); },
              ThrowsMessage<InvalidArgument>(Not(HasSubstr("\n"))));
}

TEST(ParseInteger, StrictWithRange) {
  EXPECT_EQ(ParseInteger("3", "--strides", 1, 100), 3);
  EXPECT_EQ(ParseInteger("+7", "--strides", 1, 100), 7);
  EXPECT_THAT([] { ParseInteger("-1", "--strides", 1, std::numeric_limits<long>::max()); },
              ThrowsMessage<InvalidArgument>(
                  HasSubstr("invalid value '-1' for --strides: out of range; must be an integer "
                            "of at least 1")));
  EXPECT_THAT([] { ParseInteger("1.5", "--strides", 1, 10); },
              ThrowsMessage<InvalidArgument>(HasSubstr(
                  "'1.5' for --strides: not an integer; must be an integer from 1 to 10")));
  for (const char* bad :
       {"", "abc", "nan", "1e3", " 2", "2 ", "0", "11", "+-1", "99999999999999999999999"}) {
    EXPECT_THROW(ParseInteger(bad, "n", 1, 10), InvalidArgument) << "'" << bad << "'";
  }
}

// ---------------------------------------------------------------- assignments

TEST(ParseAssignment, NameEqualsValue) {
  const Assignment a = ParseAssignment("slope=0.02", "--set");
  EXPECT_EQ(a.name, "slope");
  EXPECT_EQ(a.value, 0.02);
  EXPECT_THAT([] { ParseAssignment("slope", "--set"); },
              ThrowsMessage<InvalidArgument>(HasSubstr(
                  "invalid --set 'slope': expected NAME=VALUE, for example --set slope=0.1")));
  EXPECT_THAT([] { ParseAssignment("=1", "--set"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("the name before '=' is empty")));
  EXPECT_THAT([] { ParseAssignment("slope=", "--set"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("invalid value '' for --set slope: empty")));
  EXPECT_THAT([] { ParseAssignment("slope=0.02x", "--set"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'0.02x' for --set slope: not a number")));
  EXPECT_THAT([] { ParseAssignment("slope=a=b", "--set"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'a=b' for --set slope")));
}

class AssignmentsTest : public ::testing::Test {
 protected:
  Layout p_{"parameter", {{"slope", "rad", 0.009, ""}, {"mass", "kg", 1.0, ""}}};
  Layout y_{"continuous state", {{"theta", "rad", 0.2, ""}, {"dtheta", "rad/s", -0.2, ""}}};
  Layout z_{"discrete state", {{"leg", "1", 0, ""}}};
};

TEST_F(AssignmentsTest, WritesValuesByName) {
  Eigen::VectorXd p = p_.Defaults();
  const auto names = ApplyAssignments({"mass=2.5", "slope=-0.01"}, "--set", "model m", {{&p_, &p}});
  EXPECT_EQ(names, (std::vector<std::string>{"mass", "slope"}));
  EXPECT_EQ(p[0], -0.01);
  EXPECT_EQ(p[1], 2.5);
}

TEST_F(AssignmentsTest, UnknownNameListsKnownNamesAndChangesNothing) {
  Eigen::VectorXd p = p_.Defaults();
  EXPECT_THAT(
      [&] {
        ApplyAssignments({"mass=3", "slop=0.1"}, "--set", "model m", {{&p_, &p}});
      },
      ThrowsMessage<UnknownName>(
          HasSubstr("unknown parameter 'slop' in --set slop=0.1 for model m; known: "
                    "slope, mass")));
  EXPECT_EQ(p[1], 1.0);  // mass=3 came before the error but was not applied
}

TEST_F(AssignmentsTest, SeveralTargetsAndRepeatedNames) {
  Eigen::VectorXd y = y_.Defaults(), z = z_.Defaults();
  ApplyAssignments({"leg=1", "dtheta=-0.3"}, "--init", "model m", {{&y_, &y}, {&z_, &z}});
  EXPECT_EQ(y[1], -0.3);
  EXPECT_EQ(z[0], 1.0);
  EXPECT_THAT(
      [&] {
        ApplyAssignments({"x=1"}, "--init", "model m", {{&y_, &y}, {&z_, &z}});
      },
      ThrowsMessage<UnknownName>(
          HasSubstr("unknown continuous state or discrete state 'x' in --init x=1 for model m; "
                    "known: theta, dtheta, leg")));
  EXPECT_THAT(
      [&] {
        ApplyAssignments({"theta=1", "theta=2"}, "--init", "", {{&y_, &y}});
      },
      ThrowsMessage<InvalidArgument>(HasSubstr("--init names 'theta' twice; give each name once")));
  const Layout empty("discrete state", {});
  Eigen::VectorXd none(0);
  EXPECT_THAT(
      [&] {
        ApplyAssignments({"q=1"}, "--init", "model m", {{&empty, &none}});
      },
      ThrowsMessage<UnknownName>(HasSubstr("it has none")));
}

// ---------------------------------------------------------------- CSV

TEST(Csv, HeaderAndFullPrecisionRows) {
  Eigen::MatrixXd rows(2, 3);
  rows << 0.0, 0.1, 1.0 / 3.0, 1e-300, -2.5, 123456789.0;
  const std::string text = FormatCsv({"t", "theta", "a,b"}, rows);
  std::istringstream in(text);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,theta,\"a,b\"");
  // Every number reads back to the same double, bit for bit (%.17g).
  for (int r = 0; r < 2; ++r) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream fields(line);
    std::string field;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::getline(fields, field, ','));
      EXPECT_EQ(std::strtod(field.c_str(), nullptr), rows(r, c)) << field;
    }
  }
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_EQ(FormatCsvNumber(0.1), "0.10000000000000001");
}

TEST(Csv, RefusesNonFiniteAndBadShapes) {
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(3, 2);
  rows(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(
      [&] {
        FormatCsv({"a", "b"}, rows);
      },
      ThrowsMessage<InvalidArgument>(HasSubstr("row 1, column 'b' is nan")));
  EXPECT_THROW(FormatCsvNumber(std::numeric_limits<double>::infinity()), InvalidArgument);
  EXPECT_THROW(FormatCsv({"a"}, Eigen::MatrixXd::Zero(1, 2)), InvalidArgument);
  EXPECT_THROW(FormatCsv({"a", "a"}, Eigen::MatrixXd::Zero(1, 2)), InvalidArgument);
  EXPECT_THROW(FormatCsv({}, Eigen::MatrixXd::Zero(1, 0)), InvalidArgument);
}

// ---------------------------------------------------------------- JSON

class Pendulum final : public ModelImpl<Pendulum, 2, 1> {
 public:
  Pendulum()
      : ModelImpl(
            "pendulum", "a pendulum that bounces off a wall",
            Layout("continuous state", {{"q", "rad", 0.3, "angle"}, {"dq", "rad/s", 0.0, "rate"}}),
            Layout("discrete state", {{"hits", "1", 0, "wall hits"}}),
            Layout("parameter", {{"e", "1", 0.9, "restitution"}}),
            {{"wall", Direction::kFalling, 2, "q reaches 0"}},
            {{"dq"}, {"dq"}, {"q"}, "at the wall"}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double*, T* dydt) const {
    dydt[0] = y[1];
    dydt[1] = -sin(y[0]);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0];
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double* z, const double* p, T* yp, double* zp) const {
    yp[0] = y[0];
    yp[1] = -p[0] * y[1];
    zp[0] = z[0] + 1;
    return true;
  }
};

TEST(Json, NamedValuesInLayoutOrderWithNullForNonFinite) {
  const Layout y("continuous state", {{"zeta", "1", 0, ""}, {"alpha", "1", 0, ""}});
  const Json j = NamedValues(y, Eigen::Vector2d(1.5, std::nan("")));
  EXPECT_EQ(j.dump(), R"({"zeta":1.5,"alpha":null})");
  EXPECT_THROW(NamedValues(y, Eigen::Vector3d::Zero()), InvalidArgument);
  EXPECT_TRUE(JsonNumber(INFINITY).is_null());
  EXPECT_EQ(JsonNumber(0.1).get<double>(), 0.1);
  EXPECT_FALSE(AllFinite(Eigen::Vector2d(1, NAN)));
  EXPECT_TRUE(AllFinite(Eigen::Vector2d(1, 2)));
  // Shortest round-trip printing: 0.1 stays 0.1, 1/3 keeps 17 significant digits.
  EXPECT_EQ(DumpJson(Json{{"a", 0.1}, {"b", 1.0 / 3.0}}),
            "{\n  \"a\": 0.1,\n  \"b\": 0.3333333333333333\n}\n");
}

TEST(Json, ModelDescription) {
  const Pendulum m;
  const Json j = ModelToJson(m);
  EXPECT_EQ(j["name"], "pendulum");
  ASSERT_EQ(j["continuous_states"].size(), 2u);
  EXPECT_EQ(j["continuous_states"][1]["name"], "dq");
  EXPECT_EQ(j["continuous_states"][1]["unit"], "rad/s");
  EXPECT_EQ(j["parameters"][0]["default"], 0.9);
  EXPECT_EQ(j["parameters"][0]["description"], "restitution");
  EXPECT_EQ(j["discrete_states"][0]["name"], "hits");
  EXPECT_EQ(j["events"][0]["name"], "wall");
  EXPECT_EQ(j["events"][0]["direction"], "falling");
  EXPECT_EQ(j["events"][0]["priority"], 2);
  EXPECT_EQ(j["section"]["free"], Json::array({"dq"}));
  EXPECT_EQ(j["section"]["dependent"], Json::array({"q"}));
  EXPECT_EQ(j["default_state"].dump(), R"({"q":0.3,"dq":0.0})");
}

// ---------------------------------------------------------------- atomic files

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/hybridgait_io_test.XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    for (const std::string& f : Files()) ::unlink((dir_ + "/" + f).c_str());
    ::chmod(dir_.c_str(), 0700);
    ::rmdir(dir_.c_str());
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
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string dir_;
};

TEST_F(AtomicFileTest, WritesAndReplaces) {
  const std::string path = dir_ + "/out.csv";
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(Read(path), "first\n");
  WriteFileAtomically(path, [](std::ostream& os) { os << "second\n"; });
  EXPECT_EQ(Read(path), "second\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"out.csv"});  // no temporary left
  WriteCsvFile(dir_ + "/t.csv", {"t"}, Eigen::MatrixXd::Constant(1, 1, 2.0));
  EXPECT_EQ(Read(dir_ + "/t.csv"), "t\n2\n");
}

TEST_F(AtomicFileTest, MissingDirectoryIsBadInputAndLeavesNothing) {
  const std::string path = dir_ + "/missing/out.csv";
  EXPECT_THAT([&] { WriteFileAtomically(path, "x"); },
              ThrowsMessage<InvalidArgument>(
                  HasSubstr("cannot write '" + path + "': directory '" + dir_ +
                            "/missing' does not exist; create it or choose another path")));
  EXPECT_THAT([&] { CheckWritablePath(dir_); },
              ThrowsMessage<InvalidArgument>(HasSubstr("it is a directory")));
  EXPECT_THROW(CheckWritablePath(""), InvalidArgument);
  EXPECT_THROW(CheckWritablePath(dir_ + "/"), InvalidArgument);
  EXPECT_TRUE(Files().empty());
}

TEST_F(AtomicFileTest, ThrowingWriterLeavesOldContentAndNoTemporary) {
  const std::string path = dir_ + "/out.csv";
  WriteFileAtomically(path, "old\n");
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& os) {
                                     os << "partial";
                                     throw InvalidArgument("formatting failed");
                                   }),
               InvalidArgument);
  EXPECT_EQ(Read(path), "old\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"out.csv"});
  // A CSV that cannot be formatted (NaN) is never written either.
  EXPECT_THROW(WriteCsvFile(dir_ + "/nan.csv", {"a"}, Eigen::MatrixXd::Constant(1, 1, NAN)),
               InvalidArgument);
  EXPECT_EQ(Files(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFileTest, FailedWriteRemovesTemporaryAndNamesReason) {
  // Make write(2) fail half-way with EFBIG: limit the file size for this process (and ignore the
  // SIGXFSZ that would otherwise end it), then restore the limit.
  const std::string path = dir_ + "/big.csv";
  WriteFileAtomically(path, "old\n");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    WriteFileAtomically(path, std::string(100000, 'x'));
  } catch (const Error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_THAT(message,
              AllOf(HasSubstr("cannot write '" + path + "': write failed: "), HasSubstr("large")));
  EXPECT_EQ(Read(path), "old\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"big.csv"});
}

TEST_F(AtomicFileTest, UnwritableDirectory) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  ASSERT_EQ(::chmod(dir_.c_str(), 0500), 0);
  EXPECT_THAT([&] { WriteFileAtomically(dir_ + "/out.csv", "x"); },
              ThrowsMessage<InvalidArgument>(HasSubstr("is not writable")));
}

}  // namespace
}  // namespace hybridgait
