// The job fields' declarations (hybridgait/jobs/job_fields.h): every field of every job kind is
// declared once, with a key that names it uniquely, the number fields with their own spec's key
// and example, and a visitor reaches the job's own members (the const overloads read them).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hybridgait/jobs/job_fields.h"

namespace hybridgait {
namespace {

// Collects (key, kind) of every field, the groups' fields included, and checks what each kind
// must hold.
struct KeyCollector {
  std::vector<std::string> keys;
  std::vector<std::string> groups;
  void Add(const FieldInfo& f) {
    EXPECT_NE(std::string(f.key), "");
    EXPECT_NE(f.use & kEveryField, 0u) << f.key;
    keys.emplace_back(f.key);
  }
  template <typename T>
  void operator()(const NumberField& f, const std::optional<T>&, const OptionPlaces&) {
    Add(f.info);
    EXPECT_EQ(std::string(f.info.key), f.spec.key);
    EXPECT_EQ(std::string(f.info.example), f.spec.example);
    EXPECT_EQ(std::is_integral_v<T>, f.spec.type == OptionType::kInteger) << f.info.key;
    EXPECT_EQ(f.info.help.rfind(f.spec.HelpText(), 0), 0u) << f.info.key;
  }
  template <typename E>
  void operator()(const ChoiceField<E>& f, const std::optional<E>&) {
    Add(f.info);
    EXPECT_TRUE(f.table.Find(f.info.example).has_value()) << f.info.key;
    if (!f.info.default_text.empty()) {
      EXPECT_TRUE(f.table.Find(f.info.default_text).has_value()) << f.info.key;
    }
  }
  void operator()(const FlagField& f, const bool&) { Add(f.info); }
  void operator()(const TextField& f, const std::string&) { Add(f.info); }
  void operator()(const TextField& f, const std::optional<std::string>&) { Add(f.info); }
  void operator()(const NamesField& f, const std::vector<std::string>&) {
    Add(f.info);
    EXPECT_NE(std::string(f.cli_example).find(','), std::string::npos) << f.info.key;
  }
  void operator()(const BoundsField& f, const std::vector<ParameterBounds>&) { Add(f.info); }
  void operator()(const NearField& f, const std::optional<CurveNear>&, const std::string&) {
    Add(f.info);
  }
  void operator()(const ModelField& f, const std::string&) { Add(f.info); }
  void operator()(const AssignmentsField& f, const std::vector<std::string>&,
                  const std::vector<std::pair<std::string, double>>&) {
    Add(f.info);
  }
  void operator()(const GroupField& g, const ModelInputOptions& m) {
    groups.emplace_back(g.name);
    VisitFields(m, *this);
  }
  void operator()(const GroupField& g, const IntegratorFlags& i) {
    groups.emplace_back(g.name);
    VisitFields(i, *this);
  }
};

template <typename Job>
KeyCollector Collect() {
  const Job job{};
  KeyCollector c;
  VisitFields(job, c);
  return c;
}

template <typename Job>
void ExpectUniqueKeys(const char* what) {
  const KeyCollector c = Collect<Job>();
  std::set<std::string> seen;
  for (const std::string& k : c.keys) EXPECT_TRUE(seen.insert(k).second) << what << ": " << k;
  // Every job takes the model inputs and the integrator settings, once each.
  EXPECT_EQ(c.groups, (std::vector<std::string>{"model", "integrator"})) << what;
  for (const char* k : {"model", "set", "init", "raw_init", "rtol", "atol", "t_max", "method"}) {
    EXPECT_EQ(seen.count(k), 1u) << what << ": " << k;
  }
}

TEST(JobFields, EveryJobKindDeclaresEachKeyOnce) {
  ExpectUniqueKeys<SimulateJob>("simulate");
  ExpectUniqueKeys<FindCycleJob>("find_cycle");
  ExpectUniqueKeys<ContinueJob>("continue");
  ExpectUniqueKeys<BifurcationsJob>("bifurcations");
  ExpectUniqueKeys<CurveJob>("curve");
  ExpectUniqueKeys<OptimizeJob>("optimize");
}

TEST(JobFields, FindCycleFieldsInHelpOrder) {
  const KeyCollector c = Collect<FindCycleJob>();
  EXPECT_EQ(c.keys, (std::vector<std::string>{
                        "model", "set", "init", "raw_init", "free", "periodic", "floquet",
                        "fixed_period", "strides", "shooting", "segments", "max_iterations",
                        "residual_tolerance", "rtol", "atol", "t_max", "method"}));
}

// A visitor that writes through the references: every number field set to its spec's example
// ends in the job's own member (so a field cannot point at a copy or at another member).
struct SetExamples {
  std::map<std::string, double> set;
  template <typename T>
  void operator()(const NumberField& f, std::optional<T>& value, OptionPlaces& places) {
    value = static_cast<T>(std::stod(f.spec.example));
    places.Set(f.spec.key, std::string("here:") + f.spec.key);
    set[f.spec.key] = static_cast<double>(*value);
  }
  template <typename... A>
  void operator()(const A&...) {}
  void operator()(const GroupField&, IntegratorFlags& i) { VisitFields(i, *this); }
};

TEST(JobFields, VisitorWritesTheJobsOwnMembers) {
  FindCycleJob job;
  SetExamples v;
  VisitFields(job, v);
  ASSERT_TRUE(job.strides && job.segments && job.max_iterations && job.residual_tolerance);
  EXPECT_EQ(static_cast<double>(*job.strides), v.set.at("strides"));
  EXPECT_EQ(static_cast<double>(*job.max_iterations), v.set.at("max_iterations"));
  EXPECT_EQ(*job.residual_tolerance, v.set.at("residual_tolerance"));
  ASSERT_TRUE(job.integrator.rtol.has_value());
  EXPECT_EQ(*job.integrator.rtol, v.set.at("rtol"));
  ASSERT_NE(job.places.Find("strides"), nullptr);
  EXPECT_EQ(*job.places.Find("strides"), "here:strides");
  ASSERT_NE(job.integrator.places.Find("rtol"), nullptr);

  BifurcationsJob tree;
  VisitFields(tree, v);
  ASSERT_TRUE(tree.max_period && tree.branch.to);
  // The tree's own numbers are placed with its first branch's.
  EXPECT_NE(tree.branch.places.Find("max_period"), nullptr);
}

// The first branch's fields of continue, bifurcations and curve are one declaration
// (field::VisitBranchFields): the same keys in the same order around each job's own fields, and
// the jobs' texts where they differ.
TEST(JobFields, FirstBranchFieldsAreDeclaredOnceForTheThreeJobs) {
  const std::vector<std::string> branch{"param", "to", "step", "max_step", "max_points"};
  const auto branch_keys = [&](const std::vector<std::string>& keys) {
    std::vector<std::string> out;
    for (const std::string& k : keys) {
      if (std::find(branch.begin(), branch.end(), k) != branch.end()) out.push_back(k);
    }
    return out;
  };
  EXPECT_EQ(branch_keys(Collect<ContinueJob>().keys), branch);
  EXPECT_EQ(branch_keys(Collect<BifurcationsJob>().keys), branch);
  EXPECT_EQ(branch_keys(Collect<CurveJob>().keys), branch);

  // The helper alone: param and to, the job's fields, then the steps, with the given texts.
  struct Texts {
    std::vector<std::string> keys, help;
    void operator()(const TextField& f, const std::string&) { Add(f.info); }
    void operator()(const NumberField& f, const std::optional<double>&, const OptionPlaces&) {
      Add(f.info);
    }
    void operator()(const NumberField& f, const std::optional<long>&, const OptionPlaces&) {
      Add(f.info);
    }
    void Add(const FieldInfo& f) {
      keys.emplace_back(f.key);
      help.push_back(f.help);
    }
  } v;
  field::BranchTexts t;
  t.param_help = "The curve's parameter";
  t.step_default = "0.5";
  t.max_step_default = "1";
  t.max_points_default = "9";
  const CurveJob job;
  bool between = false;
  field::VisitBranchFields(v, t, job.param, job.to, job.step, job.max_step, job.max_points,
                           job.places, [&] {
                             between = true;
                             EXPECT_EQ(v.keys.size(), 2u);
                           });
  EXPECT_TRUE(between);
  EXPECT_EQ(v.keys, branch);
  EXPECT_EQ(v.help[0], "The curve's parameter");
  EXPECT_EQ(v.help[2], option::kStep.HelpText() + " (default 0.5)");
  EXPECT_EQ(v.help[4], option::kMaxPoints.HelpText() + " (default 9)");
}

TEST(JobFields, FlagsFollowTheKeys) {
  FieldInfo f;
  f.key = "residual_tolerance";
  EXPECT_EQ(f.Flag(), "--residual-tolerance");
  const NumberField n = field::Num(option::kMaxIterations, "50", "N");
  EXPECT_EQ(n.info.help, option::kMaxIterations.HelpText() + " (default 50)");
  EXPECT_EQ(n.info.default_text, "50");
}

}  // namespace
}  // namespace hybridgait
