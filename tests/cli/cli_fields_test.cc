// The command line's flags from the job fields (apps/hybridgait/cli_fields.h): every field offered
// on the command line is one flag of its subcommand, a flag's parse checks only the value's type,
// and the range is checked once, when the job is resolved, naming the flag and the typed text.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "builtin_models.h"
#include "cli_fields.h"
#include "hybridgait/core/errors.h"

namespace hybridgait::cli {
namespace {

using ::testing::HasSubstr;

// The flags and positionals that `job`'s fields declare for the command line.
struct CliNames {
  std::set<std::string>* names;
  template <typename Field, typename... Members>
  void operator()(const Field& f, Members&... members) const {
    if constexpr (std::is_same_v<Field, GroupField>) {
      (VisitFields(members, *this), ...);
    } else if (f.info.On(kCliField)) {
      names->insert(std::is_same_v<Field, ModelField> ? std::string("MODEL") : f.info.Flag());
    }
  }
};

template <typename Job>
void ExpectOneFlagPerField(const char* what) {
  Job job;
  CLI::App app;
  AddJobOptions(&app, &job);
  std::set<std::string> declared, registered;
  VisitFields(job, CliNames{&declared});
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_name() == "--help") continue;
    registered.insert(o->get_name());
  }
  EXPECT_EQ(registered, declared) << what;
  EXPECT_GT(declared.size(), 8u) << what;  // model inputs and integrator settings included
}

TEST(CliFields, EveryCommandLineFieldIsOneFlag) {
  ExpectOneFlagPerField<SimulateJob>("simulate");
  ExpectOneFlagPerField<FindCycleJob>("find_cycle");
  ExpectOneFlagPerField<ContinueJob>("continue");
  ExpectOneFlagPerField<BifurcationsJob>("bifurcations");
  ExpectOneFlagPerField<CurveJob>("curve");
  ExpectOneFlagPerField<OptimizeJob>("optimize");
}

void Parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
}

TEST(CliFields, RangeIsCheckedWhenTheJobIsResolvedNamingTheTypedText) {
  FindCycleJob job;
  CLI::App app;
  AddJobOptions(&app, &job);
  // Out of range, but a number of the right type: the parse takes it as given.
  Parse(app, {"simplest_walker", "--strides", "+0", "--rtol", "0.50"});
  ASSERT_TRUE(job.strides.has_value());
  EXPECT_EQ(*job.strides, 0);
  ASSERT_NE(job.places.Text("strides"), nullptr);
  EXPECT_EQ(*job.places.Text("strides"), "+0");
  EXPECT_EQ(job.places.Find("strides"), nullptr);  // no study place: messages name the flag
  EXPECT_THAT([&] { ResolveFindCycleJob(job, Models()); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  "invalid value '0.50' for --rtol: must lie in [1e-14, 0.001]; give a "
                  "relative tolerance such as 1e-10"));
  job.integrator.rtol.reset();
  EXPECT_THAT([&] { ResolveFindCycleJob(job, Models()); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  "invalid value '+0' for --strides: out of range; must be an integer from 1 to "
                  "1000"));
  job.strides = 2;
  job.places.texts.clear();
  EXPECT_NO_THROW(ResolveFindCycleJob(job, Models()));
}

TEST(CliFields, ParseChecksTheTypeOnly) {
  FindCycleJob job;
  CLI::App app;
  AddJobOptions(&app, &job);
  EXPECT_THAT([&] { Parse(app, {"simplest_walker", "--strides", "1.5"}); },
              ::testing::Throws<InvalidArgument>(::testing::Property(
                  &InvalidArgument::what,
                  HasSubstr("invalid value '1.5' for --strides: not an integer; must be an "
                            "integer from 1 to 1000"))));
  FindCycleJob other;
  CLI::App app2;
  AddJobOptions(&app2, &other);
  EXPECT_THAT([&] { Parse(app2, {"simplest_walker", "--floquet", "fdd"}); },
              ::testing::Throws<UnknownName>(::testing::Property(
                  &UnknownName::what, HasSubstr("unknown Floquet method 'fdd' for --floquet"))));
}

// The curve's --near NAME2=VALUE is parsed into the job's typed start (a name and a number), as
// --set's assignments are; that the name is --with's is checked when the job is resolved.
TEST(CliFields, CurveNearIsANameAndANumber) {
  CurveJob job;
  CLI::App app;
  AddJobOptions(&app, &job);
  Parse(app, {"compass_gait", "--type", "fold", "--param", "mh", "--to", "11", "--with", "slope",
              "--near", "slope=0.0766"});
  ASSERT_TRUE(job.near.has_value());
  EXPECT_EQ(job.near->name, "slope");
  EXPECT_EQ(job.near->value, 0.0766);
  job.near->name = "mh";
  EXPECT_THAT([&] { ResolveCurveJob(job, Models(), false); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  "--near names 'mh'; it takes the second parameter: --near slope=VALUE"));
  CurveJob other;
  CLI::App app2;
  AddJobOptions(&app2, &other);
  EXPECT_THAT([&] { Parse(app2, {"compass_gait", "--near", "slope"}); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  "invalid --near 'slope': expected NAME=VALUE, for example --near slope=0.1"));
}

}  // namespace
}  // namespace hybridgait::cli
