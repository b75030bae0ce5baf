// Study files (TOML, read with toml++): strict parsing into hybridgait::Study.
//
// Strictness is the point: a misspelt key in a study silently taking its default would make a
// result that looks right and is not. So every table lists the keys it accepts, every value is
// type-checked here (its range when the job is resolved, by the job layer: CheckStudy, with the
// place recorded here), and names are checked against the model when a registry is given, all
// before the study runs anything.
#include "hybridgait/study/study.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <type_traits>
#include <unordered_map>
#include <toml++/toml.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/model.h"
#include "hybridgait/core/name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/jobs/job_fields.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/parallel.h"
#include "hybridgait/scan/sweep.h"  // LinearValues, LogValues

namespace hybridgait {
namespace {

// Jobs that no job starts from (their results are grids of outcomes or many optima, not one
// cycle; a sweep's points are cycles, and a job starts from one of them by start_point /
// start_near).
bool IsGridKind(StudyJobKind kind) {
  return kind == StudyJobKind::kBasin || kind == StudyJobKind::kOrbitDiagram ||
         kind == StudyJobKind::kBifurcationDiagram || kind == StudyJobKind::kBifurcationCurve ||
         kind == StudyJobKind::kOptimalGaits;
}

// Messages: "FILE:LINE: PATH: what". `path` is a TOML path ("jobs[1].strides").
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}

  std::string Where(const toml::node* node, const std::string& path) const {
    std::string s = file_;
    if (node != nullptr && node->source().begin.line > 0) {
      s += ":" + std::to_string(node->source().begin.line);
    }
    return path.empty() ? s : s + ": " + path;
  }
  [[noreturn]] void Fail(const toml::node* node, const std::string& path,
                         const std::string& what) const {
    throw InvalidArgument(Where(node, path) + ": " + what);
  }
  [[noreturn]] void FailName(const toml::node* node, const std::string& path,
                             const std::string& what) const {
    throw UnknownName(Where(node, path) + ": " + what);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// A branch point by index (negative: from the end); a branch has at most kMaxPoints points.
constexpr OptionSpec kStartPoint{"start_point", OptionType::kInteger, -1e6, 1e6 - 1, false, "0",
                                 "a branch or sweep point's index", "Point of the start branch or sweep"};

std::string Join(const std::string& table, const std::string& key) {
  return table.empty() ? key : table + "." + key;
}

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

// Throws naming the first key of `table` that is not in `allowed`.
void CheckKeys(const Context& c, const toml::table& table, const std::string& path,
               const std::vector<std::string>& allowed, const std::string& extra_hint = "") {
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    bool known = false;
    for (const std::string& a : allowed) known |= (a == k);
    if (!known) {
      c.FailName(&node, Join(path, k),
                 "unknown key '" + k + "'" + extra_hint + "; known keys here: " +
                     JoinNames(allowed) + "; remove it or fix its spelling");
    }
  }
}

std::string GetString(const Context& c, const toml::node& node, const std::string& path,
                      const std::string& example) {
  const auto* s = node.as_string();
  if (s == nullptr) {
    c.Fail(&node, path, std::string("must be a string, got ") + TypeName(node) +
                            "; write e.g. " + path.substr(path.rfind('.') + 1) + " = \"" +
                            example + "\"");
  }
  return s->get();
}

double GetNumber(const Context& c, const toml::node& node, const std::string& path,
                 const std::string& example) {
  double x = 0;
  if (const auto* i = node.as_integer()) {
    x = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    x = f->get();
  } else {
    c.Fail(&node, path, std::string("must be a number, got ") + TypeName(node) + "; write e.g. " +
                            path.substr(path.rfind('.') + 1) + " = " + example);
  }
  if (!std::isfinite(x)) {
    c.Fail(&node, path, "must be a finite number, got " + NumberForMessage(x) + "; write e.g. " +
                            path.substr(path.rfind('.') + 1) + " = " + example);
  }
  return x;
}

// The value of option `spec` at `node`: a TOML integer for an integer option, an integer or float
// for a real one, within the schema's range.
double GetOption(const Context& c, const toml::node& node, const std::string& path,
                 const OptionSpec& spec) {
  const std::string key = path.substr(path.rfind('.') + 1);
  const std::string fix = "write e.g. " + key + " = " + spec.example;
  double x = 0;
  if (spec.type == OptionType::kInteger) {
    const auto* i = node.as_integer();
    if (i == nullptr) {
      c.Fail(&node, path, std::string("must be an integer, got ") + TypeName(node) + "; " + fix);
    }
    const int64_t v = i->get();
    x = static_cast<double>(v);
    if (!spec.Accepts(x)) {
      c.Fail(&node, path, spec.RangeText() + ", got " + std::to_string(v) + "; " + fix);
    }
    return x;
  }
  x = GetNumber(c, node, path, spec.example);
  if (!spec.Accepts(x)) {
    c.Fail(&node, path, spec.RangeText() + ", got " + NumberForMessage(x) + "; " + fix);
  }
  return x;
}

long GetIntegerOption(const Context& c, const toml::node& node, const std::string& path,
                      const OptionSpec& spec) {
  return static_cast<long>(GetOption(c, node, path, spec));
}

// The value of a job layer's option `spec` at `node`, of its type (a TOML integer for an integer
// option, a finite integer or float for a real one); its place is recorded in `places`, where the
// job layer names it if the value is out of the schema's range.
double GetReal(const Context& c, const toml::node& node, const std::string& path,
               const OptionSpec& spec, OptionPlaces* places) {
  const double x = GetNumber(c, node, path, spec.example);
  places->Set(spec.key, c.Where(&node, path));
  return x;
}

long GetInteger(const Context& c, const toml::node& node, const std::string& path,
                const OptionSpec& spec, OptionPlaces* places) {
  const auto* i = node.as_integer();
  if (i == nullptr) {
    const std::string key = path.substr(path.rfind('.') + 1);
    c.Fail(&node, path, std::string("must be an integer, got ") + TypeName(node) + "; write e.g. " +
                            key + " = " + spec.example);
  }
  places->Set(spec.key, c.Where(&node, path));
  return static_cast<long>(i->get());  // int64_t: long on the platforms built for
}

// One of `known` (a name such as an algorithm), else UnknownName listing them.
std::string GetChoice(const Context& c, const toml::node& node, const std::string& path,
                      const std::vector<std::string>& known, const std::string& what) {
  const std::string v = GetString(c, node, path, known.front());
  for (const std::string& k : known) {
    if (k == v) return v;
  }
  c.FailName(&node, path, "unknown " + what + " '" + v + "'; known: " + JoinNames(known));
}

// A name of `table` (hybridgait/core/name_table.h), the unknown name reported at its line.
// `example` is the name a message about a value that is not a string suggests (default: the
// table's first).
template <typename E>
E GetEnum(const Context& c, const toml::node& node, const std::string& path,
          const NameTable<E>& table, const char* example = nullptr) {
  const std::string v = GetString(c, node, path, example != nullptr ? example : table.begin()->name);
  if (const std::optional<E> e = table.Find(v)) return *e;
  c.FailName(&node, path, table.UnknownText(v));
}

bool GetBool(const Context& c, const toml::node& node, const std::string& path) {
  const auto* b = node.as_boolean();
  if (b == nullptr) {
    c.Fail(&node, path, std::string("must be a boolean, got ") + TypeName(node) +
                            "; write true or false");
  }
  return b->get();
}

std::vector<std::string> GetNames(const Context& c, const toml::node& node,
                                  const std::string& path, const std::string& example,
                                  const std::string& what = "state") {
  const auto* a = node.as_array();
  const std::string key = path.substr(path.rfind('.') + 1);
  if (a == nullptr) {
    c.Fail(&node, path, std::string("must be an array of names, got ") + TypeName(node) +
                            "; write e.g. " + key + " = [" + example + "]");
  }
  std::vector<std::string> names;
  for (size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    const auto* s = e.as_string();
    if (s == nullptr) {
      c.Fail(&e, path + "[" + std::to_string(k) + "]",
             std::string("must be a name (a string), got ") + TypeName(e) + "; write e.g. " +
                 key + " = [" + example + "]");
    }
    for (const std::string& n : names) {
      if (n == s->get()) {
        c.Fail(&e, path + "[" + std::to_string(k) + "]",
               what + " '" + n + "' is named twice; name each " + what + " once");
      }
    }
    names.push_back(s->get());
  }
  if (names.empty()) {
    c.Fail(&node, path, "must name at least one " + what + "; write e.g. " + key + " = [" + example +
                            "]" + (what == "state" ? " or leave it out for the model's default" : ""));
  }
  return names;
}

const toml::table& GetTable(const Context& c, const toml::node& node, const std::string& path) {
  const auto* t = node.as_table();
  if (t == nullptr) {
    c.Fail(&node, path, std::string("must be a table, got ") + TypeName(node) + "; write [" +
                            path + "] on a line of its own, then NAME = VALUE lines");
  }
  return *t;
}

bool ValidName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (const char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

std::vector<std::pair<std::string, double>> GetAssignments(const Context& c,
                                                           const toml::node& node,
                                                           const std::string& path) {
  const toml::table& t = GetTable(c, node, path);
  std::vector<std::pair<std::string, double>> out;
  for (auto&& [key, value] : t) {
    const std::string k(key.str());
    out.emplace_back(k, GetNumber(c, value, Join(path, k), "0.2"));
  }
  return out;
}

// An [integrator] table (the study's, or a job's own at `path`).
StudyIntegrator GetIntegrator(const Context& c, const toml::node& node, const std::string& path) {
  StudyIntegrator out;
  const toml::table& t = GetTable(c, node, path);
  CheckKeys(c, t, path, {"rtol", "atol", "t_max", "method"});
  if (const toml::node* v = t.get("rtol")) out.rtol = GetReal(c, *v, path + ".rtol", option::kRtol, &out.places);
  if (const toml::node* v = t.get("atol")) out.atol = GetReal(c, *v, path + ".atol", option::kAtol, &out.places);
  if (const toml::node* v = t.get("t_max")) {
    out.t_max = GetReal(c, *v, path + ".t_max", option::kTMax, &out.places);
  }
  if (const toml::node* v = t.get("method")) {
    out.method = GetEnum(c, *v, path + ".method", kIntegratorMethods);
  }
  return out;
}

// The model's names, for the checks against a registry.
void CheckNamesIn(const Context& c, const toml::node* node, const std::string& path,
                  const std::string& name, const std::vector<const Layout*>& layouts,
                  const std::string& what, const std::string& model) {
  std::vector<std::string> known;
  for (const Layout* l : layouts) {
    if (l->Find(name)) return;
    for (int i = 0; i < l->size(); ++i) known.push_back((*l)[i].name);
  }
  c.FailName(node, path,
             "unknown " + what + " '" + name + "' of model " + model + "; known: " +
                 (known.empty() ? std::string("none") : JoinNames(known)) + "; fix the name");
}

// One grid axis, an inline table: {param = "slope", from = 0.01, to = 0.02, n = 11, spacing =
// "log"} or {param = "slope", values = [...]}; a basin axis names a state and has from, to, n.
GridJob::Axis GetAxis(const Context& c, const toml::node& node, const std::string& path,
                           bool basin) {
  const toml::table& t = GetTable(c, node, path);
  const char* name_key = basin ? "state" : "param";
  const std::string example = basin ? "{state = \"dgamma\", from = -0.1, to = 0.1, n = 21}"
                                    : "{param = \"slope\", from = 0.01, to = 0.02, n = 11}";
  if (basin) {
    CheckKeys(c, t, path, {"state", "from", "to", "n"});
  } else {
    CheckKeys(c, t, path, {"param", "from", "to", "n", "spacing", "values"});
  }
  GridJob::Axis a;
  a.where = c.Where(&node, path);
  const toml::node* name = t.get(name_key);
  if (name == nullptr) c.Fail(&node, path, std::string("names no ") + name_key + "; write e.g. " + example);
  a.name = GetString(c, *name, path + "." + name_key, basin ? "dgamma" : "slope");
  if (const toml::node* v = t.get("values")) {
    for (const char* key : {"from", "to", "n", "spacing"}) {
      if (const toml::node* x = t.get(key)) {
        c.Fail(x, path + "." + key, "values and from/to/n/spacing exclude each other; give a "
                                    "list of values or a range, not both");
      }
    }
    const auto* list = v->as_array();
    if (list == nullptr) {
      c.Fail(v, path + ".values", std::string("must be an array of numbers, got ") + TypeName(*v) +
                                      "; write e.g. values = [0.01, 0.012, 0.015]");
    }
    if (list->empty()) {
      c.Fail(v, path + ".values", "is empty; give at least one value, e.g. values = [0.01, 0.012]");
    }
    for (size_t k = 0; k < list->size(); ++k) {
      const std::string at = path + ".values[" + std::to_string(k) + "]";
      const double x = GetNumber(c, *list->get(k), at, "0.01");
      for (double e : a.values) {
        if (e == x) c.Fail(list->get(k), at, NumberForMessage(x) + " is given twice; give each value once");
      }
      a.values.push_back(x);
    }
    return a;
  }
  const toml::node* from = t.get("from");
  const toml::node* to = t.get("to");
  const toml::node* n = t.get("n");
  if (from == nullptr || to == nullptr || n == nullptr) {
    c.Fail(&node, path, std::string("needs from, to and n") + (basin ? "" : " (or values)") +
                            "; write e.g. " + example);
  }
  a.from = GetOption(c, *from, path + ".from", option::kGridEnd);
  a.to = GetOption(c, *to, path + ".to", option::kGridEnd);
  a.n = static_cast<int>(GetIntegerOption(c, *n, path + ".n", basin ? option::kBasinCount : option::kGridCount));
  if (!(a.from < a.to)) {
    c.Fail(to, path + ".to", "the range [" + NumberForMessage(a.from) + ", " + NumberForMessage(a.to) +
                                 "] is " + (a.from == a.to ? "empty" : "inverted") +
                                 "; give from < to (a sweep runs from its first value)");
  }
  std::string spacing = "linear";
  if (const toml::node* sp = t.get("spacing")) {
    spacing = GetChoice(c, *sp, path + ".spacing", {"linear", "log"}, "spacing");
  }
  if (spacing == "log") {
    if (!(a.from > 0 || a.to < 0)) {
      c.Fail(t.get("spacing"), path + ".spacing",
             "log spacing needs from and to of one sign, neither zero; use spacing = \"linear\"");
    }
    a.values = LogValues(a.from, a.to, a.n);
  } else {
    a.values = LinearValues(a.from, a.to, a.n);
  }
  return a;
}

// The jobs read so far, with their names and kinds counted as they are added: each job's lookups
// (its default name, a repeated name, its start) take constant time, so that reading a study of n
// jobs takes time linear in n.
class EarlierJobs {
 public:
  const std::vector<StudyJob>& jobs() const { return jobs_; }
  // The earlier job of that name, or null.
  const StudyJob* Find(const std::string& name) const {
    const auto it = by_name_.find(name);
    return it == by_name_.end() ? nullptr : &jobs_[it->second];
  }
  int Count(StudyJobKind kind) const {
    const auto it = by_kind_.find(static_cast<int>(kind));
    return it == by_kind_.end() ? 0 : it->second;
  }
  void Add(StudyJob job) {
    by_name_.emplace(job.name, jobs_.size());
    ++by_kind_[static_cast<int>(job.kind)];
    jobs_.push_back(std::move(job));
  }
  std::vector<StudyJob> Take() { return std::move(jobs_); }

 private:
  std::vector<StudyJob> jobs_;
  std::unordered_map<std::string, size_t> by_name_;
  std::unordered_map<int, int> by_kind_;
};

// The job's kind (required), one of kStudyJobKinds.
StudyJobKind GetJobKind(const Context& c, const toml::node& node, const toml::table& t,
                        const std::string& path) {
  const toml::node* kind = t.get("kind");
  if (kind == nullptr) {
    c.Fail(&node, path, "has no kind; add kind = \"simulate\", \"find_cycle\", \"continue\" or "
                        "\"optimize\"");
  }
  return GetEnum(c, *kind, path + ".kind", kStudyJobKinds, "find_cycle");
}

// The job's name: given, or the kind (kind_2, kind_3, ... if the kind repeats); unique.
std::string GetJobName(const Context& c, const toml::node& node, const toml::table& t,
                       const std::string& path, StudyJobKind kind, const EarlierJobs& earlier) {
  std::string name;
  if (const toml::node* n = t.get("name")) {
    name = GetString(c, *n, path + ".name", "cycle");
    if (!ValidName(name) || name == "summary") {
      c.Fail(n, path + ".name",
             "invalid job name '" + name +
                 "': use 1 to 64 letters, digits, '_' or '-' (not 'summary'); it names the "
                 "job's output files");
    }
  } else {
    name = ToString(kind);
    const int repeat = 1 + earlier.Count(kind);
    if (repeat > 1) name += "_" + std::to_string(repeat);
  }
  if (earlier.Find(name) != nullptr) {
    const toml::node* n = t.get("name");
    c.Fail(n != nullptr ? n : &node, n != nullptr ? path + ".name" : path,
           "job name '" + name + "' is already used by an earlier job; give " +
               "this job another name = \"...\"");
  }
  return name;
}

// The job's start (an earlier job; job->start) and, from a continue or sweep job, the point it
// starts from (job->start_point or job->start_near, exactly one).
void GetJobStart(const Context& c, const toml::table& t, const std::string& path,
                 const EarlierJobs& earlier, StudyJob* out) {
  StudyJob& job = *out;
  const StudyJob* from = nullptr;
  if (const toml::node* s = t.get("start")) {
    job.start = GetString(c, *s, path + ".start", "cycle");
    from = earlier.Find(job.start);
    if (from == nullptr || IsGridKind(from->kind)) {
      std::vector<std::string> names;  // the first few, so that the line stays readable
      size_t more = 0;
      for (const StudyJob& e : earlier.jobs()) {
        if (IsGridKind(e.kind)) continue;
        if (names.size() < 10) {
          names.push_back(e.name);
        } else {
          ++more;
        }
      }
      if (more > 0) names.push_back("and " + std::to_string(more) + " more");
      c.FailName(s, path + ".start",
                 "'" + job.start + "' is not " +
                     (from == nullptr ? "an earlier job"
                                      : "a simulate, find_cycle, continue, optimize or sweep job") +
                     "; start names an earlier simulate, find_cycle, continue, optimize or sweep "
                     "job (" +
                     (names.empty() ? std::string("there is none before this one")
                                    : "here: " + JoinNames(names)) +
                     "), or leave it out to start from [init]");
    }
  }
  // The point of a continue or sweep start: start_point or start_near, exactly one.
  const toml::node* sp = t.get("start_point");
  const toml::node* sn = t.get("start_near");
  const bool branch_start = from != nullptr && from->kind == StudyJobKind::kContinue;
  const bool sweep_start = from != nullptr && from->kind == StudyJobKind::kSweep;
  if (!branch_start && !sweep_start && (sp != nullptr || sn != nullptr)) {
    const char* key = sp != nullptr ? "start_point" : "start_near";
    c.Fail(sp != nullptr ? sp : sn, path + "." + key,
           std::string(key) + " chooses a point of a branch or a sweep, but start does not name a "
           "continue or sweep job; name one with start = \"BRANCH\" or remove " + key);
  }
  if (sweep_start && from->As<GridJob>().axes.size() > 1 && sn != nullptr) {
    c.Fail(sn, path + ".start_near",
           "'" + job.start + "' sweeps two parameters, so start_near cannot choose its point; give "
           "start_point = K (the point's index, j * " + std::to_string(from->As<GridJob>().axes[0].values.size()) +
           " + i for x value i and y value j)");
  }
  if (branch_start || sweep_start) {
    if (sp != nullptr && sn != nullptr) {
      c.Fail(sn, path + ".start_near", "start_point and start_near exclude each other; give one");
    }
    if (sp == nullptr && sn == nullptr) {
      c.Fail(t.get("start"), path + ".start",
             branch_start ? "'" + job.start + "' is a continue job: choose its point with start_point "
                            "= K (0 the first, -1 the last) or start_near = VALUE (of " +
                                from->As<ContinueJob>().param + ")"
                          : "'" + job.start + "' is a sweep: choose its point with start_point = K "
                            "(its index, 0 the first, -1 the last)" +
                            (from->As<GridJob>().axes.size() == 1
                                 ? " or start_near = VALUE (of " + from->As<GridJob>().axes[0].name + ")"
                                 : std::string()));
    }
    if (sp != nullptr) job.start_point = GetIntegerOption(c, *sp, path + ".start_point", kStartPoint);
    if (sn != nullptr) job.start_near = GetNumber(c, *sn, path + ".start_near", "0.012");
  }
}

// The study reader's side of the job fields (hybridgait/jobs/job_fields.h): each field offered
// in a study is read from the job's table at its key, type-checked, and its place recorded for
// the range check when the job is resolved. The model inputs and the integrator settings are the
// job's [set], [init] and [integrator] tables, read by ParseJob for every kind.
class StudyFields {
 public:
  StudyFields(const Context& c, const toml::node& node, const toml::table& t, std::string path)
      : c_(c), node_(node), t_(t), path_(std::move(path)) {}

  template <typename T>
  void operator()(const NumberField& f, std::optional<T>& value, OptionPlaces& places) const {
    const toml::node* n = Get(f.info);
    if (n == nullptr) return;
    if constexpr (std::is_integral_v<T>) {
      value = GetInteger(c_, *n, Sub(f.info), f.spec, &places);
    } else {
      value = GetReal(c_, *n, Sub(f.info), f.spec, &places);
    }
  }
  template <typename E>
  void operator()(const ChoiceField<E>& f, std::optional<E>& value) const {
    if (const toml::node* n = Get(f.info)) value = GetEnum(c_, *n, Sub(f.info), f.table);
  }
  void operator()(const FlagField& f, bool& value) const {
    if (const toml::node* n = Get(f.info)) value = GetBool(c_, *n, Sub(f.info));
  }
  void operator()(const TextField& f, std::string& value) const {
    if (const toml::node* n = Get(f.info)) value = Text(f, *n);
  }
  void operator()(const TextField& f, std::optional<std::string>& value) const {
    if (const toml::node* n = Get(f.info)) value = Text(f, *n);
  }
  void operator()(const NamesField& f, std::vector<std::string>& names) const {
    if (const toml::node* n = Get(f.info)) names = GetNames(c_, *n, Sub(f.info), f.study_example, f.what);
  }
  // bounds = {NAME = [LO, HI], ...}; that each name is varied is checked once vary is read too.
  void operator()(const BoundsField& f, std::vector<ParameterBounds>& bounds) const {
    const toml::node* n = Get(f.info);
    if (n == nullptr) return;
    const toml::table& b = GetTable(c_, *n, Sub(f.info));
    for (auto&& [key, value] : b) {
      const std::string name(key.str());
      const std::string at = Sub(f.info) + "." + name;
      const auto* pair = value.as_array();
      if (pair == nullptr || pair->size() != 2) {
        c_.Fail(&value, at, "must be [LO, HI]; write e.g. " + name + " = [0.0, 0.3]");
      }
      ParameterBounds r;
      r.name = name;
      r.lower = GetNumber(c_, *pair->get(0), at + "[0]", "0.0");
      r.upper = GetNumber(c_, *pair->get(1), at + "[1]", "0.3");
      if (!(r.lower < r.upper)) {
        c_.Fail(&value, at, "LO must be below HI, got [" + NumberForMessage(r.lower) + ", " +
                                NumberForMessage(r.upper) + "]; write e.g. " + name + " = [" +
                                NumberForMessage(r.upper) + ", " + NumberForMessage(r.lower) +
                                "]");
      }
      bounds.push_back(std::move(r));
    }
  }
  // near = VALUE of the second parameter, `with`.
  void operator()(const NearField& f, std::optional<CurveNear>& near,
                  const std::string& with) const {
    if (const toml::node* n = Get(f.info)) {
      near = CurveNear{with, GetNumber(c_, *n, Sub(f.info), f.info.example)};
    }
  }
  // A grid axis: x, or y (named differently from x, which is required before it).
  void operator()(const AxisField& f, std::vector<GridJob::Axis>& axes) const {
    const toml::node* n = Get(f.info);
    if (n == nullptr) return;
    axes.push_back(GetAxis(c_, *n, Sub(f.info), f.basin));
    if (f.index == 1 && axes.size() == 2 && axes[1].name == axes[0].name) {
      c_.Fail(n, Sub(f.info), "x and y both vary '" + axes[0].name + "'; give two different names");
    }
  }
  // along = {param = NAME, from, to, n} or {param = NAME, values = [...]}: a grid axis of at
  // least two values (that param is no varied one is checked once vary is read too).
  void operator()(const AlongField& f, AlongSpec& along) const {
    const toml::node* n = Get(f.info);
    if (n == nullptr) return;
    GridJob::Axis a = GetAxis(c_, *n, Sub(f.info), false);
    if (a.values.size() < 2) {
      c_.Fail(n, Sub(f.info), "needs at least two values, got " + std::to_string(a.values.size()) +
                                  "; give n >= 2 (or a longer values list)");
    }
    along.along.param = a.name;
    along.along.values = std::move(a.values);
    along.where = a.where;
  }
  void operator()(const LimitField& f, long& value) const {
    if (const toml::node* n = Get(f.info)) value = GetIntegerOption(c_, *n, Sub(f.info), f.spec);
  }
  template <typename... Group>
  void operator()(const GroupField&, Group&...) const {}

 private:
  // The field's node, or null if the study leaves it out (a required field: the message).
  const toml::node* Get(const FieldInfo& f) const {
    if (!f.On(kStudyField)) return nullptr;
    const toml::node* n = t_.get(f.key);
    if (n == nullptr && f.required != nullptr) c_.Fail(&node_, path_, f.required);
    return n;
  }
  std::string Sub(const FieldInfo& f) const { return path_ + "." + f.key; }
  std::string Text(const TextField& f, const toml::node& n) const {
    std::string v = GetString(c_, n, Sub(f.info), f.info.example);
    if (f.nonempty && v.empty()) {  // never silently the default
      c_.Fail(&n, Sub(f.info), std::string("must not be empty; write e.g. ") + f.info.key +
                                   " = \"" + f.info.example + "\" or leave it out for the default");
    }
    return v;
  }

  const Context& c_;
  const toml::node& node_;
  const toml::table& t_;
  std::string path_;
};

// The study keys of a job kind's fields, in declaration order.
struct StudyKeys {
  std::vector<const char*>* keys;
  template <typename Field, typename... Members>
  void operator()(const Field& f, Members&...) const {
    if constexpr (!std::is_same_v<Field, GroupField>) {
      if (f.info.On(kStudyField)) keys->push_back(f.info.key);
    }
  }
};
template <typename Job>
std::vector<const char*> JobKeys() {
  std::vector<const char*> keys;
  const Job job{};
  VisitFields(job, StudyKeys{&keys});
  return keys;
}

// The keys of a job of `kind` besides the ones every job takes (kind, name, start, ...).
std::vector<const char*> KindKeys(StudyJobKind kind) {
  switch (kind) {
    case StudyJobKind::kSimulate: return JobKeys<SimulateJob>();
    case StudyJobKind::kFindCycle: return JobKeys<FindCycleJob>();
    case StudyJobKind::kContinue: return JobKeys<ContinueJob>();
    case StudyJobKind::kBifurcationDiagram: return JobKeys<BifurcationsJob>();
    case StudyJobKind::kBifurcationCurve: return JobKeys<CurveJob>();
    case StudyJobKind::kOptimize: return JobKeys<OptimizeJob>();
    case StudyJobKind::kOptimalGaits: return JobKeys<OptimalGaitsJob>();
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram: {
      std::vector<const char*> keys;
      const GridJob grid{};
      VisitFields(grid, kind, StudyKeys{&keys});
      return keys;
    }
  }
  return {};
}

// A job's own keys, by its fields; then the checks between fields.
template <typename Job>
Job ReadJob(const Context& c, const toml::node& node, const toml::table& t,
            const std::string& path) {
  Job x;
  VisitFields(x, StudyFields(c, node, t, path));
  return x;
}

void CheckEnds(const Context& c, const toml::table& t, const std::string& path,
               const ContinueJob& x) {
  if (x.from && x.to && *x.from == *x.to) {
    c.Fail(t.get("to"), path + ".to", "from and to are both " + NumberForMessage(*x.to) +
                                          "; give a different end value");
  }
}

// A continue job's own keys.
ContinueJob ReadContinueJob(const Context& c, const toml::node& node, const toml::table& t,
                            const std::string& path) {
  ContinueJob x = ReadJob<ContinueJob>(c, node, t, path);
  CheckEnds(c, t, path, x);
  return x;
}

// A bifurcation_diagram job's own keys: its first branch's, then the tree's.
BifurcationsJob ReadBifurcationsJob(const Context& c, const toml::node& node,
                                    const toml::table& t, const std::string& path) {
  BifurcationsJob b = ReadJob<BifurcationsJob>(c, node, t, path);
  CheckEnds(c, t, path, b.branch);
  return b;
}

// Bounds only of varied parameters.
void CheckBounds(const Context& c, const toml::table& t, const std::string& path,
                 const OptimizeJob& x) {
  for (const ParameterBounds& r : x.bounds) {
    if (std::find(x.vary.begin(), x.vary.end(), r.name) != x.vary.end()) continue;
    const toml::node* at = t.get("bounds")->as_table()->get(r.name);
    c.FailName(at, path + ".bounds." + r.name,
               "'" + r.name + "' is not varied; bound only names in vary (" + JoinNames(x.vary) +
                   ")");
  }
}

// An optimize job's own keys.
OptimizeJob ReadOptimizeJob(const Context& c, const toml::node& node, const toml::table& t,
                            const std::string& path) {
  OptimizeJob x = ReadJob<OptimizeJob>(c, node, t, path);
  CheckBounds(c, t, path, x);
  return x;
}

// An optimal_gaits job's own keys: an optimize job's, and along, whose parameter is not varied.
OptimalGaitsJob ReadOptimalGaitsJob(const Context& c, const toml::node& node,
                                    const toml::table& t, const std::string& path) {
  OptimalGaitsJob x = ReadJob<OptimalGaitsJob>(c, node, t, path);
  CheckBounds(c, t, path, x.optimize);
  const std::string& param = x.along.along.param;
  const std::vector<std::string>& vary = x.optimize.vary;
  if (std::find(vary.begin(), vary.end(), param) != vary.end()) {
    const toml::node* along = t.get("along");
    const toml::node* at = along->as_table()->get("param");
    c.Fail(at != nullptr ? at : along, path + ".along.param",
           "'" + param + "' is varied too (vary = [" + JoinNames(vary) +
               "]); sweep a parameter that is not varied");
  }
  return x;
}

// A bifurcation_curve job's own keys: the `curve` subcommand's flags; near is the value of the
// second parameter.
CurveJob ReadCurveJob(const Context& c, const toml::node& node, const toml::table& t,
                      const std::string& path) {
  CurveJob x = ReadJob<CurveJob>(c, node, t, path);
  if (x.with == x.param) {
    c.Fail(t.get("with"), path + ".with", "names the continued parameter '" + x.param +
                                               "' again; name a second, different parameter");
  }
  return x;
}

// A grid job's own keys, by its fields; then its start and its size.
GridJob ParseGridJob(const Context& c, const toml::node& node, const toml::table& t,
                     const std::string& path, const EarlierJobs& earlier,
                     const StudyJob& job) {
  const bool basin = job.kind == StudyJobKind::kBasin;
  GridJob grid;
  grid.max_points = basin ? kDefaultBasinGridPoints : kDefaultGridPoints;
  VisitFields(grid, job.kind, StudyFields(c, node, t, path));
  if (basin) {
    const toml::node* s = t.get("start");
    const StudyJob* from = earlier.Find(job.start);
    if (s == nullptr || from == nullptr ||
        (from->kind != StudyJobKind::kFindCycle && from->kind != StudyJobKind::kContinue &&
         from->kind != StudyJobKind::kOptimize && from->kind != StudyJobKind::kSweep)) {
      c.Fail(s != nullptr ? s : &node, s != nullptr ? path + ".start" : path,
             "a basin is the basin of a cycle: start must name an earlier find_cycle or optimize "
             "job (or a continue or sweep job, with its point); add e.g. start = \"cycle\" after a "
             "find_cycle job of that name");
    }
  }
  // The grid's size against its limit, here, so that a typo does not start a week-long run.
  const toml::node* mp = t.get("max_points");
  double size = 1;
  for (const GridJob::Axis& a : grid.axes) size *= static_cast<double>(a.values.empty() ? a.n : static_cast<long>(a.values.size()));
  const std::string too_many = GridSizeProblem(size, grid.max_points);
  if (!too_many.empty()) {
    c.Fail(mp != nullptr ? mp : &node, mp != nullptr ? path + ".max_points" : path, too_many);
  }
  // And its work (points x strides per point), for the jobs that simulate a fixed number of
  // strides per point.
  const BasinOptions basin_defaults;
  const OrbitDiagramOptions orbit_defaults;
  const double strides =
      basin ? static_cast<double>(grid.max_strides.value_or(basin_defaults.max_strides))
      : job.kind == StudyJobKind::kOrbitDiagram
          ? static_cast<double>(grid.transient_strides.value_or(orbit_defaults.transient_strides)) +
                static_cast<double>(grid.recorded_strides.value_or(orbit_defaults.recorded_strides))
          : 0;
  const std::string too_long = GridWorkProblem(size, strides);
  if (!too_long.empty()) c.Fail(&node, path, too_long);
  return grid;
}

StudyJob ParseJob(const Context& c, const toml::node& node, size_t index,
                  const EarlierJobs& earlier) {
  const std::string path = "jobs[" + std::to_string(index) + "]";
  const auto* table = node.as_table();
  if (table == nullptr) {
    c.Fail(&node, path, std::string("must be a table, got ") + TypeName(node) +
                            "; write each job as a [[jobs]] table with kind = \"simulate\", "
                            "\"find_cycle\", \"continue\" or \"optimize\"");
  }
  const toml::table& t = *table;
  StudyJob job;
  job.where = c.Where(&node, path);
  job.kind = GetJobKind(c, node, t, path);
  const std::string k = ToString(job.kind);
  std::vector<std::string> keys{"kind", "name", "start", "start_point", "start_near", "set", "init",
                                "integrator"};
  for (const char* key : KindKeys(job.kind)) keys.emplace_back(key);
  CheckKeys(c, t, path, keys,
            std::string(k == "optimize" || k == "optimal_gaits" ? " for an " : " for a ") + k +
                " job");
  job.name = GetJobName(c, node, t, path, job.kind, earlier);
  GetJobStart(c, t, path, earlier, &job);
  if (const toml::node* n = t.get("set")) job.set = GetAssignments(c, *n, path + ".set");
  if (const toml::node* n = t.get("init")) {
    job.init = GetAssignments(c, *n, path + ".init");
    if (!job.start.empty()) {
      c.Fail(n, path + ".init", "a job that starts from '" + job.start + "' starts from its state "
             "exactly; remove init or start");
    }
  }
  if (const toml::node* n = t.get("integrator")) job.integrator = GetIntegrator(c, *n, path + ".integrator");

  switch (job.kind) {
    case StudyJobKind::kSimulate:
      job.options = ReadJob<SimulateJob>(c, node, t, path);
      break;
    case StudyJobKind::kFindCycle:
      job.options = ReadJob<FindCycleJob>(c, node, t, path);
      break;
    case StudyJobKind::kContinue:
      job.options = ReadContinueJob(c, node, t, path);
      break;
    case StudyJobKind::kBifurcationDiagram:
      job.options = ReadBifurcationsJob(c, node, t, path);
      break;
    case StudyJobKind::kBifurcationCurve:
      job.options = ReadCurveJob(c, node, t, path);
      break;
    case StudyJobKind::kOptimize:
      job.options = ReadOptimizeJob(c, node, t, path);
      break;
    case StudyJobKind::kOptimalGaits:
      job.options = ReadOptimalGaitsJob(c, node, t, path);
      break;
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram:
      job.options = ParseGridJob(c, node, t, path, earlier, job);
      break;
  }
  return job;
}

// Names of the study against the model (only with a registry).
void CheckAgainstModel(const Context& c, const toml::table& root, const Study& s,
                       const ModelRegistry& models) {
  const toml::node* model_node = root.get("model");
  if (!models.Contains(s.model)) {
    c.FailName(model_node, "model",
               "unknown model '" + s.model + "'; known: " + JoinNames(models.Names()));
  }
  const std::unique_ptr<HybridModel> m = models.Create(s.model);
  const auto node_at = [&](const std::string& table, const std::string& key) -> const toml::node* {
    const toml::node* t = root.get(table);
    if (t == nullptr || !t->is_table()) return t;
    const toml::node* n = t->as_table()->get(key);
    return n != nullptr ? n : t;
  };
  for (const auto& [name, value] : s.set) {
    CheckNamesIn(c, node_at("set", name), "set." + name, name, {&m->parameters()}, "parameter",
                 m->name());
  }
  for (const auto& [name, value] : s.init) {
    CheckNamesIn(c, node_at("init", name), "init." + name, name,
                 {&m->continuous_states(), &m->discrete_states()}, "state", m->name());
  }
  const toml::node* jobs_node = root.get("jobs");
  const toml::array* jobs = jobs_node != nullptr ? jobs_node->as_array() : nullptr;
  for (size_t j = 0; j < s.jobs.size(); ++j) {
    const StudyJob& job = s.jobs[j];
    const toml::node* job_node = jobs != nullptr ? jobs->get(j) : nullptr;
    const toml::table* t = job_node != nullptr ? job_node->as_table() : nullptr;
    const std::string path = "jobs[" + std::to_string(j) + "]";
    const auto at = [&](const char* key) -> const toml::node* {
      return t != nullptr && t->get(key) != nullptr ? t->get(key) : nullptr;
    };
    for (const char* table : {"set", "init"}) {
      const toml::node* tn = at(table);
      const bool set = table == std::string("set");
      for (const auto& [name, value] : set ? job.set : job.init) {
        const toml::node* n = tn != nullptr && tn->is_table() && tn->as_table()->get(name) != nullptr
                                  ? tn->as_table()->get(name)
                                  : tn;
        const std::string key = path + "." + table + "." + name;
        if (set) {
          CheckNamesIn(c, n, key, name, {&m->parameters()}, "parameter", m->name());
        } else {
          CheckNamesIn(c, n, key, name, {&m->continuous_states(), &m->discrete_states()}, "state", m->name());
        }
      }
    }
    static const std::vector<std::string> kNone;
    const auto* cycle = std::get_if<FindCycleJob>(&job.options);
    const auto* gaits = std::get_if<OptimalGaitsJob>(&job.options);
    const auto* optimize = gaits != nullptr ? &gaits->optimize : std::get_if<OptimizeJob>(&job.options);
    const auto* branch = std::get_if<ContinueJob>(&job.options);
    const GridJob* grid = job.grid();
    for (const auto* list : {cycle ? &cycle->free : &kNone, cycle ? &cycle->periodic : &kNone}) {
      const char* key = cycle && list == &cycle->free ? "free" : "periodic";
      for (const std::string& name : *list) {
        CheckNamesIn(c, at(key), path + "." + key, name, {&m->continuous_states()},
                     "continuous state", m->name());
      }
    }
    for (const std::string& name : optimize ? optimize->vary : kNone) {
      CheckNamesIn(c, at("vary"), path + ".vary", name, {&m->parameters()}, "parameter", m->name());
    }
    std::vector<std::string> outputs;
    for (const auto& o : m->outputs()) outputs.push_back(o.name);
    const std::string objective =
        optimize && optimize->objective ? *optimize->objective : std::string();
    if (!objective.empty() && objective != kMaxAbsMultiplierObjective &&
        std::find(outputs.begin(), outputs.end(), objective) == outputs.end()) {
      const std::vector<std::string>& known = outputs;
      c.FailName(at("objective"), path + ".objective",
                 "unknown stride output '" + objective + "' of model " + m->name() +
                     "; known: " + JoinNames(known));
    }
    if (branch != nullptr) {
      CheckNamesIn(c, at("param"), path + ".param", branch->param, {&m->parameters()}, "parameter",
                   m->name());
    }
    if (gaits != nullptr && gaits->along.along.param != kAlongMaxMultiplier &&
        !m->parameters().Find(gaits->along.along.param)) {
      const toml::node* along = at("along");
      const toml::node* name = along != nullptr && along->is_table() &&
                                       along->as_table()->get("param") != nullptr
                                   ? along->as_table()->get("param")
                                   : along;
      std::vector<std::string> known;
      for (int i = 0; i < m->parameters().size(); ++i) known.push_back(m->parameters()[i].name);
      known.emplace_back(kAlongMaxMultiplier);
      c.FailName(name, path + ".along.param",
                 "unknown parameter '" + gaits->along.along.param + "' of model " + m->name() +
                     "; known: " + JoinNames(known) + "; fix the name");
    }
    if (const auto* curve = std::get_if<CurveJob>(&job.options)) {
      CheckNamesIn(c, at("param"), path + ".param", curve->param, {&m->parameters()}, "parameter",
                   m->name());
      CheckNamesIn(c, at("with"), path + ".with", curve->with, {&m->parameters()}, "parameter",
                   m->name());
    }
    for (size_t a = 0; grid != nullptr && a < grid->axes.size(); ++a) {
      const char* key = a == 0 ? "x" : "y";
      const toml::node* axis = at(key);
      const toml::node* name_node = axis != nullptr && axis->is_table() &&
                                            axis->as_table()->get(job.kind == StudyJobKind::kBasin ? "state" : "param")
                                        ? axis->as_table()->get(job.kind == StudyJobKind::kBasin ? "state" : "param")
                                        : axis;
      const std::string& name = grid->axes[a].name;
      if (job.kind != StudyJobKind::kBasin) {
        CheckNamesIn(c, name_node, path + "." + key + ".param", name, {&m->parameters()}, "parameter", m->name());
        continue;
      }
      CheckNamesIn(c, name_node, path + "." + key + ".state", name, {&m->continuous_states()},
                   "continuous state", m->name());
      const SectionSpec& sec = m->section();
      for (const auto* list : {&sec.dependent, &sec.fixed}) {
        if (std::find(list->begin(), list->end(), name) != list->end()) {
          std::vector<std::string> own;
          for (int i = 0; i < m->ny(); ++i) {
            const std::string& state = m->continuous_states()[i].name;
            if (std::find(sec.dependent.begin(), sec.dependent.end(), state) == sec.dependent.end() &&
                std::find(sec.fixed.begin(), sec.fixed.end(), state) == sec.fixed.end()) {
              own.push_back(state);
            }
          }
          c.Fail(name_node, path + "." + key + ".state",
                 "'" + name + "' is not a coordinate of the section of " + m->name() + " (it is " +
                     (list == &sec.dependent ? "dependent" : "fixed") + "); choose one of " + JoinNames(own));
        }
      }
    }
    const std::string plot_y = branch != nullptr ? branch->plot_y : "";
    if (!plot_y.empty() && !m->HasOutput(plot_y) && !m->continuous_states().Find(plot_y)) {
      std::vector<std::string> known;
      for (const OutputSpec& out : m->outputs()) known.push_back(out.name);
      for (int i = 0; i < m->ny(); ++i) known.push_back(m->continuous_states()[i].name);
      c.FailName(at("plot_y"), path + ".plot_y",
                 "unknown plot quantity '" + plot_y + "' for model " + m->name() +
                     "; known: " + JoinNames(known));
    }
  }
}

std::string DefaultName(const std::string& file) {
  std::string base = file.substr(file.find_last_of('/') == std::string::npos
                                     ? 0
                                     : file.find_last_of('/') + 1);
  const std::string ext = ".toml";
  if (base.size() > ext.size() && base.compare(base.size() - ext.size(), ext.size(), ext) == 0) {
    base.resize(base.size() - ext.size());
  }
  // Characters a name may not hold become '_', so that the default output folder is a plain name.
  for (char& ch : base) {
    if (!ValidName(std::string(1, ch))) ch = '_';
  }
  if (base.size() > 64) base.resize(64);
  return base.empty() ? std::string("study") : base;
}

}  // namespace

std::vector<std::pair<std::string, double>> MergeValues(
    std::vector<std::pair<std::string, double>> base,
    const std::vector<std::pair<std::string, double>>& overrides) {
  for (const auto& [name, value] : overrides) {
    bool found = false;
    for (auto& entry : base) {
      if (entry.first == name) {
        entry.second = value;
        found = true;
      }
    }
    if (!found) base.emplace_back(name, value);
  }
  return base;
}

std::vector<std::pair<std::string, double>> JobSet(const Study& study, const StudyJob& job) {
  return MergeValues(study.set, job.set);
}

std::vector<std::pair<std::string, double>> JobInit(const Study& study, const StudyJob& job) {
  return MergeValues(study.init, job.init);
}

StudyIntegrator JobIntegrator(const Study& study, const StudyJob& job) {
  StudyIntegrator out = study.integrator;
  const StudyIntegrator& own = job.integrator;
  if (own.rtol) out.rtol = own.rtol;
  if (own.atol) out.atol = own.atol;
  if (own.t_max) out.t_max = own.t_max;
  if (own.method) out.method = own.method;
  for (const auto& [key, place] : own.places.places) out.places.Set(key, place);
  return out;
}

Study ParseStudy(std::string_view text, const std::string& file_name,
                 const ModelRegistry* models) {
  const Context c(file_name);
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    std::string line = file_name;
    if (e.source().begin.line > 0) line += ":" + std::to_string(e.source().begin.line);
    throw InvalidArgument(line + ": not a valid TOML file: " + std::string(e.description()) +
                          "; fix the syntax (see the study format in the README)");
  }
  CheckKeys(c, root, "",
            {"name", "description", "model", "plugins", "raw_init", "set", "init", "integrator",
             "jobs"});
  Study s;
  s.file = file_name;
  if (const toml::node* n = root.get("plugins")) {
    const std::vector<std::string> paths = GetNames(c, *n, "plugins", "\"my_models.so\"", "plugin");
    const std::filesystem::path dir = std::filesystem::path(file_name).parent_path();
    for (size_t k = 0; k < paths.size(); ++k) {
      const std::string where = "plugins[" + std::to_string(k) + "]";
      if (paths[k].empty()) c.Fail(n, where, "empty path; give the path of a plugin's .so file");
      const std::filesystem::path p(paths[k]);
      s.plugins.push_back({p.is_absolute() ? p.string() : (dir / p).string(),
                           c.Where(n->as_array()->get(k), where)});
    }
  }
  if (const toml::node* n = root.get("name")) {
    s.name = GetString(c, *n, "name", "my_study");
    if (!ValidName(s.name)) {
      c.Fail(n, "name", "invalid study name '" + s.name +
                            "': use 1 to 64 letters, digits, '_' or '-'; it names the default "
                            "output folder study-NAME");
    }
  } else {
    s.name = DefaultName(file_name);
  }
  if (const toml::node* n = root.get("description")) {
    s.description = GetString(c, *n, "description", "what this study shows");
  }
  const toml::node* model = root.get("model");
  if (model == nullptr) {
    c.Fail(nullptr, "model", "missing; add model = \"NAME\" with the name of a built-in model");
  }
  s.model = GetString(c, *model, "model", "simplest_walker");
  // A model file's path is relative to the study file.
  if (s.model.size() > 5 && s.model.compare(s.model.size() - 5, 5, ".toml") == 0 &&
      std::filesystem::path(s.model).is_relative()) {
    s.model = (std::filesystem::path(file_name).parent_path() / s.model).lexically_normal().string();
  }
  if (const toml::node* n = root.get("raw_init")) s.raw_init = GetBool(c, *n, "raw_init");
  if (const toml::node* n = root.get("set")) s.set = GetAssignments(c, *n, "set");
  if (const toml::node* n = root.get("init")) s.init = GetAssignments(c, *n, "init");
  if (const toml::node* n = root.get("integrator")) s.integrator = GetIntegrator(c, *n, "integrator");
  const toml::node* jobs = root.get("jobs");
  const toml::array* list = jobs != nullptr ? jobs->as_array() : nullptr;
  if (jobs != nullptr && list == nullptr) {
    c.Fail(jobs, "jobs", std::string("must be an array of tables, got ") + TypeName(*jobs) +
                             "; write each job as a [[jobs]] table");
  }
  if (list == nullptr || list->empty()) {
    c.Fail(jobs, "jobs", "the study has no jobs; add at least one [[jobs]] table with kind = "
                         "\"simulate\", \"find_cycle\", \"continue\" or \"optimize\"");
  }
  EarlierJobs read;
  for (size_t j = 0; j < list->size(); ++j) read.Add(ParseJob(c, *list->get(j), j, read));
  s.jobs = read.Take();
  if (models != nullptr) CheckAgainstModel(c, root, s, *models);
  return s;
}

Study ReadStudyFile(const std::string& path, const ModelRegistry* models) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  const bool exists = std::filesystem::exists(st);
  if (exists && !std::filesystem::is_regular_file(st)) {
    throw InvalidArgument("cannot read study file '" + path + "': it is " +
                          (std::filesystem::is_directory(st) ? "a directory" : "not a regular file") +
                          "; give the path of a .toml study file");
  }
  std::ifstream in;
  if (exists) in.open(path, std::ios::binary);
  if (!in.is_open()) {
    throw InvalidArgument("cannot read study file '" + path + "': " +
                          (exists ? "it is not readable (check its permissions)"
                                  : "it does not exist") +
                          "; give the path of a .toml study file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw InvalidArgument("cannot read study file '" + path + "'; check that it is a readable file");
  }
  return ParseStudy(text.str(), path, models);
}

}  // namespace hybridgait
