// The model-file reader: TOML (toml++) into the expression graph of a FileModel.
//
// Strict, as the study reader: every table lists the keys it accepts, every value is type-checked,
// every name an expression uses must be declared, and every message is one line
// "FILE:LINE: key 'x': problem; fix" naming the place in the file.
#include "hybridgait/modelfile/model_file.h"

#include <array>
#include <cctype>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "file_model.h"
#include "drawing_section.h"
#include "fourier_nodes.h"
#include "hybridgait/core/excitation.h"
#include "joint_tree.h"
#include "parameter_conditions.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/expression.h"

namespace hybridgait::modelfile {

namespace {

using modelfile_internal::ModelEquations;

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

// Messages are one line: control characters (a newline in a quoted value) become spaces.
std::string OneLine(std::string s) {
  for (char& ch : s) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
  }
  return s;
}

bool ValidIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  }
  return true;
}

const std::set<std::string>& ReservedNames() {
  static const std::set<std::string> r = {"t",   "pi",  "duration", "start", "end", "sin",
                                          "cos", "tan", "exp",      "log",   "sqrt", "atan2",
                                          "abs", "min", "max",      "if"};
  return r;
}

// A named expression resolved on first use (definitions, point coordinates, contact radii).
struct Lazy {
  const toml::node* node = nullptr;
  std::string key;
  int state = 0;  // 0: not parsed, 1: being parsed (a cycle if met again), 2: parsed
  int id = -1;
  std::function<int()> compute = nullptr;  // instead of parsing `node` (a point placed in a link's frame)
};

class Reader {
 public:
  Reader(std::string file) : file_(std::move(file)) {}

  ModelEquations Read(std::string_view text);

 private:
  // ---- Messages ----
  [[noreturn]] void Fail(const toml::node* node, const std::string& key,
                         const std::string& what) const {
    modelfile_internal::FailAt(file_, node, key, what);
  }

  // ---- Typed values ----
  const toml::table& Table(const toml::node& n, const std::string& key) const {
    const toml::table* t = n.as_table();
    if (t == nullptr) {
      Fail(&n, key, std::string("must be a table, got ") + TypeName(n) + "; write it as [" + key + "]");
    }
    return *t;
  }
  const toml::array& Array(const toml::node& n, const std::string& key, const std::string& how) const {
    const toml::array* a = n.as_array();
    if (a == nullptr) Fail(&n, key, std::string("must be an array, got ") + TypeName(n) + "; " + how);
    return *a;
  }
  std::string String(const toml::node& n, const std::string& key, const std::string& example) const {
    const auto* s = n.as_string();
    if (s == nullptr) {
      Fail(&n, key, std::string("must be a string, got ") + TypeName(n) + "; write e.g. " +
                        Leaf(key) + " = \"" + example + "\"");
    }
    return s->get();
  }
  std::string Name(const toml::node& n, const std::string& key) const {
    const std::string s = String(n, key, "theta");
    if (!ValidIdentifier(s)) {
      Fail(&n, key, "'" + s + "' is not a valid name; use 1 to 64 letters, digits and '_', "
                    "starting with a letter or '_'");
    }
    if (ReservedNames().count(s)) {
      Fail(&n, key, "'" + s + "' is a reserved name (t, pi, duration, start, end and the function "
                    "names); choose another name");
    }
    return s;
  }
  double Number(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) {
      if (!std::isfinite(f->get())) Fail(&n, key, "must be finite; write a number such as 0.5");
      return f->get();
    }
    Fail(&n, key, std::string("must be a number, got ") + TypeName(n) + "; write e.g. " + Leaf(key) + " = 0.5");
  }
  bool Bool(const toml::node& n, const std::string& key) const {
    const auto* b = n.as_boolean();
    if (b == nullptr) {
      Fail(&n, key, std::string("must be true or false, got ") + TypeName(n) + "; write e.g. " + Leaf(key) + " = true");
    }
    return b->get();
  }
  static std::string Leaf(const std::string& key) {
    const size_t dot = key.rfind('.');
    std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    const size_t br = leaf.find('[');
    return br == std::string::npos ? leaf : leaf.substr(0, br);
  }
  void CheckKeys(const toml::table& t, const std::string& path,
                 const std::vector<std::string>& allowed) const {
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      bool known = false;
      for (const std::string& a : allowed) known |= a == key;
      if (!known) {
        Fail(&node, path.empty() ? key : path + "." + key,
             "unknown key; known keys here: " + JoinNames(allowed) + "; remove it or fix its spelling");
      }
    }
  }
  // The tables of an array of tables [[key]] (none if absent).
  std::vector<const toml::table*> Tables(const toml::table& root, const std::string& key) const {
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(key);
    if (n == nullptr) return out;
    const toml::array& a = Array(*n, key, "write each entry as a [[" + key + "]] table");
    for (size_t i = 0; i < a.size(); ++i) {
      const toml::table* t = a[i].as_table();
      if (t == nullptr) {
        Fail(&a[i], key + "[" + std::to_string(i) + "]",
             std::string("must be a table, got ") + TypeName(a[i]) + "; write each entry as a [[" + key + "]] table");
      }
      out.push_back(t);
    }
    return out;
  }
  const toml::node& Required(const toml::table& t, const std::string& path, const std::string& key,
                             const std::string& fix) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) Fail(&t, path + "." + key, "missing; " + fix);
    return *n;
  }

  // ---- Names and expressions ----
  void Declare(const std::string& name, const toml::node* where, const std::string& key) {
    const auto it = declared_.find(name);
    if (it != declared_.end()) {
      Fail(where, key, "the name '" + name + "' is declared twice (first as " + it->second +
                           "); give each coordinate, rate, state, parameter, definition, point and link "
                           "its own name");
    }
    declared_[name] = key;
  }
  std::string KnownNames() const {
    std::vector<std::string> names;
    for (const auto& [n, k] : resolvable_) names.push_back(n);
    std::string s = JoinNames(names);
    return s;
  }
  int Resolve(const std::string& name) {
    if (name == "t") return g().Input(0);
    if (stride_names_) {
      if (name == "duration") return g().Input(eq_.InputOfDuration());
      for (const char* prefix : {"start.", "end."}) {
        const std::string pre(prefix);
        if (name.compare(0, pre.size(), pre) != 0) continue;
        const std::string rest = name.substr(pre.size());
        const bool start = pre == "start.";
        if (const auto i = eq_.y.Find(rest)) return g().Input(start ? eq_.InputOfStartY(*i) : eq_.InputOfEndY(*i));
        if (const auto i = eq_.z.Find(rest)) return g().Input(start ? eq_.InputOfStartZ(*i) : eq_.InputOfEndZ(*i));
      }
    }
    const auto it = resolvable_.find(name);
    if (it == resolvable_.end()) return -1;
    return it->second();
  }
  int ResolveLazy(Lazy* l) {
    if (l->state == 2) return l->id;
    if (l->state == 1) {
      Fail(l->node, l->key, "depends on itself through a cycle of definitions; break the cycle");
    }
    l->state = 1;
    l->id = l->compute ? l->compute() : Expr(*l->node, l->key);
    l->state = 2;
    return l->id;
  }
  // The node of an expression value (a string or a number).
  int Expr(const toml::node& n, const std::string& key) {
    if (n.is_integer() || n.is_floating_point()) return g().Constant(Number(n, key));
    const auto* s = n.as_string();
    if (s == nullptr) {
      Fail(&n, key, std::string("must be an expression (a string such as \"a*sin(q)\" or a "
                                "number), got ") + TypeName(n));
    }
    try {
      return Parse(s->get(), &g(), [this](const std::string& name) { return Resolve(name); },
                   "; known names: " + KnownNames());
    } catch (const ExpressionError& e) {
      std::string shown;  // the text on one line
      for (char ch : s->get()) shown += std::isprint(static_cast<unsigned char>(ch)) ? ch : ' ';
      Fail(&n, key, std::string(e.what()) + " (column " + std::to_string(e.column()) + " of \"" +
                        shown + "\"); fix the expression");
    }
  }
  int ExprOr(const toml::table& t, const std::string& path, const std::string& key, double fallback) {
    const toml::node* n = t.get(key);
    return n == nullptr ? g().Constant(fallback) : Expr(*n, path + "." + key);
  }
  // A pair of expressions [x, y].
  std::pair<const toml::node*, const toml::node*> Pair(const toml::node& n, const std::string& key) const {
    const toml::array& a = Array(n, key, "write [\"x expression\", \"y expression\"]");
    if (a.size() != 2) {
      Fail(&n, key, "must have 2 entries (x and y), has " + std::to_string(a.size()) +
                        "; write [\"x expression\", \"y expression\"]");
    }
    return {&a[0], &a[1]};
  }
  // A point given by `point = "name"`, `position = [x, y]` or `link = "NAME"` (with `at = [x, y]`
  // in the link's frame, default its origin) in table t: its x and y nodes. `link_angle` (if
  // given) receives the link's angle node, or -1 if the point is not placed on a link.
  std::pair<int, int> Place(const toml::table& t, const std::string& path, int* link_angle = nullptr) {
    const toml::node* point = t.get("point");
    const toml::node* position = t.get("position");
    const toml::node* link = t.get("link");
    if (link_angle != nullptr) *link_angle = -1;
    if ((point != nullptr) + (position != nullptr) + (link != nullptr) != 1) {
      Fail(&t, path, "its place is missing or given twice; give exactly one of point = \"NAME\" (a point of [points]), "
                     "position = [\"x\", \"y\"] and link = \"NAME\" (a link of [[joints]], with at = [\"x\", \"y\"])");
    }
    if (t.get("at") && link == nullptr) Fail(t.get("at"), path + ".at", "places a point in a link's frame; give link = \"NAME\" too, or remove it");
    if (link != nullptr) {
      const auto placed = tree_.Place(*link, t.get("at"), path);
      if (link_angle != nullptr) *link_angle = placed.angle;
      return {placed.x, placed.y};
    }
    if (point != nullptr) {
      const std::string name = String(*point, path + ".point", "hip");
      const auto it = points_.find(name);
      if (it == points_.end()) {
        std::vector<std::string> names;
        for (const auto& [n, l] : points_) names.push_back(n);
        Fail(point, path + ".point", "there is no point '" + name + "'; known points: " +
                                         (names.empty() ? "none" : JoinNames(names)) +
                                         "; declare it under [points] or fix its spelling");
      }
      return {ResolveLazy(&it->second.first), ResolveLazy(&it->second.second)};
    }
    const auto [px, py] = Pair(*position, path + ".position");
    return {Expr(*px, path + ".position[0]"), Expr(*py, path + ".position[1]")};
  }
  // The angle of what table t places: its link's (`angle` is then not allowed), else `angle`.
  int PlacedAngle(const toml::table& t, const std::string& path, int link_angle) {
    if (link_angle < 0) return ExprOr(t, path, "angle", 0);
    if (t.get("angle")) {
      Fail(t.get("angle"), path + ".angle", "what is placed on a link turns with it; remove angle (the link's joint gives it)");
    }
    return link_angle;
  }
  // State names for section lists.
  std::vector<std::string> StateList(const toml::table& t, const std::string& path, const std::string& key) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (n == nullptr) return out;
    const toml::array& a = Array(*n, path + "." + key, "write e.g. " + key + " = [\"theta\"]");
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string k = path + "." + key + "[" + std::to_string(i) + "]";
      const std::string s = String(a[i], k, "theta");
      if (!eq_.y.Find(s)) {
        Fail(&a[i], k, "'" + s + "' is not a continuous state; known: " + JoinNames(eq_.y.Names()));
      }
      for (const std::string& prev : out) {
        if (prev == s) Fail(&a[i], k, "'" + s + "' is listed twice; list each state once");
      }
      out.push_back(s);
    }
    return out;
  }
  std::vector<int> ContactList(const toml::table& t, const std::string& path, const std::string& key) const {
    std::vector<int> out;
    const toml::node* n = t.get(key);
    if (n == nullptr) return out;
    const toml::array& a = Array(*n, path + "." + key, "write e.g. " + key + " = [\"swing_foot\"]");
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string k = path + "." + key + "[" + std::to_string(i) + "]";
      const std::string s = String(a[i], k, "swing_foot");
      int found = -1;
      for (size_t c = 0; c < contact_names_.size(); ++c) {
        if (contact_names_[c] == s) found = static_cast<int>(c);
      }
      if (found < 0) {
        Fail(&a[i], k, "there is no contact '" + s + "'; known contacts: " +
                              (contact_names_.empty() ? "none" : JoinNames(contact_names_)) +
                              "; declare it as a [[contacts]] entry or fix its spelling");
      }
      for (int prev : out) {
        if (prev == found) Fail(&a[i], k, "contact '" + s + "' is listed twice");
      }
      out.push_back(found);
    }
    return out;
  }

  Graph& g() { return eq_.graph; }

  void ReadModelTable(const toml::table& root);
  void ReadLayouts(const toml::table& root);
  modelfile_internal::ReaderHooks Hooks();
  modelfile_internal::DrawingSources DrawingNames();
  void ReadJoints(const toml::table& root);
  void ReadNamedExpressions(const toml::table& root);
  void ReadBodiesAndForces(const toml::table& root);
  void ReadContacts(const toml::table& root);
  void ReadEvents(const toml::table& root);
  void ReadSection(const toml::table& root);
  void ReadOutputs(const toml::table& root);
  // Fourier excitation and actuators (the [excitation] table, [[actuators]]).
  void ReadExcitationParameters(const toml::table& root, std::vector<Variable>* p);
  void ReadExcitation();
  void ReadActuators(const toml::table& root);
  void AddActuators(std::vector<int>* h, int* energy);

  std::string file_;
  ModelEquations eq_;
  std::map<std::string, std::string> declared_;                 // name -> where declared
  std::map<std::string, std::function<int()>> resolvable_;      // expression names
  std::map<std::string, Lazy> definitions_;
  std::map<std::string, std::pair<Lazy, Lazy>> points_;
  std::vector<std::string> contact_names_;
  modelfile_internal::JointTree tree_;
  // What a [drawing] may name: contacts (centre x, y, angle, radius), bodies' centres, springs' ends.
  std::map<std::string, std::array<int, 4>> contact_geometry_;
  std::map<std::string, std::pair<int, int>> body_centres_;
  std::map<std::string, std::array<int, 4>> spring_ends_;
  bool stride_names_ = false;
  bool force_names_ = false;  // contact forces are names (in event guards only)
  const toml::table* excitation_ = nullptr;
  std::vector<std::string> excitation_names_;  // actuator names of [excitation]
  std::vector<modelfile_internal::FourierActuatorNodes> excitation_inputs_;
  int excitation_frequency_ = -1;  // parameter index
  struct Actuator {
    std::string path;
    int coordinate = -1;
    Lazy force, motor_rate, energy;
    bool has_motor_rate = false, has_energy = false;
  };
  std::vector<Actuator> actuators_;
  const toml::node* gravity_ = nullptr;
  const toml::node* potential_ = nullptr;
  const toml::table* model_table_ = nullptr;
  std::vector<int> q_in_, dq_in_;  // input nodes of the coordinates and rates
  struct PendingRate {
    int state;
    const toml::node* node;
    std::string key;
  };
  std::vector<PendingRate> pending_rates_;
};

void Reader::ReadModelTable(const toml::table& root) {
  const toml::node* m = root.get("model");
  if (m == nullptr) {
    Fail(nullptr, "model", "missing; add a [model] table with name = \"...\" and gravity = "
                           "[\"0\", \"-g\"]");
  }
  const toml::table& t = Table(*m, "model");
  model_table_ = &t;
  CheckKeys(t, "model", {"name", "description", "gravity", "potential", "floating_base", "state_order"});
  eq_.name = t.get("name") ? Name(*t.get("name"), "model.name")
                           : std::filesystem::path(file_).stem().string();
  if (!ValidIdentifier(eq_.name)) eq_.name = "model_file";
  if (const toml::node* n = t.get("description")) eq_.description = String(*n, "model.description", "my walker");
  gravity_ = &Required(t, "model", "gravity", "give the gravity vector, e.g. gravity = [\"g*sin(slope)\", \"-g*cos(slope)\"]");
  potential_ = t.get("potential");
  if (const toml::node* n = t.get("floating_base")) eq_.floating_base = Bool(*n, "model.floating_base");
}

void Reader::ReadLayouts(const toml::table& root) {
  std::vector<Variable> p, z;
  const auto tables = Tables(root, "parameters");
  for (size_t i = 0; i < tables.size(); ++i) {
    const toml::table& t = *tables[i];
    const std::string path = "parameters[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "default", "unit", "description", "lower", "upper", "lower_open", "upper_open"});
    Variable v;
    v.name = Name(Required(t, path, "name", "give the parameter a name"), path + ".name");
    Declare(v.name, t.get("name"), path + ".name");
    v.default_value = Number(Required(t, path, "default", "give its default value, e.g. default = 1.0"), path + ".default");
    v.unit = t.get("unit") ? String(*t.get("unit"), path + ".unit", "m") : "1";
    if (const toml::node* n = t.get("description")) v.description = String(*n, path + ".description", "leg length");
    if (const toml::node* n = t.get("lower")) v.lower = Number(*n, path + ".lower");
    if (const toml::node* n = t.get("upper")) v.upper = Number(*n, path + ".upper");
    if (const toml::node* n = t.get("lower_open")) v.lower_open = Bool(*n, path + ".lower_open");
    if (const toml::node* n = t.get("upper_open")) v.upper_open = Bool(*n, path + ".upper_open");
    if (!(v.lower <= v.upper)) Fail(&t, path, "lower bound above upper bound; swap them");
    std::string why;
    if (!v.InBounds(v.default_value, &why)) Fail(t.get("default"), path + ".default", why + "; give a default inside the bounds");
    p.push_back(v);
  }
  const auto dtables = Tables(root, "discrete");
  for (size_t i = 0; i < dtables.size(); ++i) {
    const toml::table& t = *dtables[i];
    const std::string path = "discrete[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "default", "unit", "description", "lower", "upper"});
    Variable v;
    v.name = Name(Required(t, path, "name", "give the discrete state a name"), path + ".name");
    Declare(v.name, t.get("name"), path + ".name");
    if (const toml::node* n = t.get("default")) v.default_value = Number(*n, path + ".default");
    v.unit = t.get("unit") ? String(*t.get("unit"), path + ".unit", "1") : "1";
    if (const toml::node* n = t.get("description")) v.description = String(*n, path + ".description", "phase");
    if (const toml::node* n = t.get("lower")) v.lower = Number(*n, path + ".lower");
    if (const toml::node* n = t.get("upper")) v.upper = Number(*n, path + ".upper");
    if (!(v.lower <= v.upper)) Fail(&t, path, "lower bound above upper bound; swap them");
    std::string why;
    if (!v.InBounds(v.default_value, &why)) Fail(t.get("default") ? t.get("default") : &t, path + ".default", why + "; give a default inside the bounds");
    z.push_back(v);
  }
  // Continuous states: coordinates, their rates, other states.
  std::vector<Variable> ys;
  std::vector<std::string> roles;  // "q", "dq", "state"
  std::vector<const toml::node*> rate_nodes;
  const auto ctables = Tables(root, "coordinates");
  if (ctables.empty()) {
    Fail(&root, "coordinates", "the model has no coordinates; add a [[coordinates]] table with "
                               "name = \"...\" for each generalized coordinate");
  }
  if (static_cast<int>(ctables.size()) > modelfile_internal::kMaxCoordinates) {
    Fail(root.get("coordinates"), "coordinates", "at most " + std::to_string(modelfile_internal::kMaxCoordinates) +
                                                     " coordinates are supported; reduce their number");
  }
  std::vector<Variable> qs, dqs;
  for (size_t i = 0; i < ctables.size(); ++i) {
    const toml::table& t = *ctables[i];
    const std::string path = "coordinates[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "rate", "unit", "rate_unit", "default", "rate_default", "description", "rate_description"});
    Variable q, dq;
    q.name = Name(Required(t, path, "name", "give the coordinate a name"), path + ".name");
    Declare(q.name, t.get("name"), path + ".name");
    dq.name = t.get("rate") ? Name(*t.get("rate"), path + ".rate") : "d" + q.name;
    Declare(dq.name, t.get("rate") ? t.get("rate") : t.get("name"), path + ".rate");
    q.unit = t.get("unit") ? String(*t.get("unit"), path + ".unit", "rad") : "1";
    dq.unit = t.get("rate_unit") ? String(*t.get("rate_unit"), path + ".rate_unit", "rad/s") : q.unit + "/time";
    if (const toml::node* n = t.get("default")) q.default_value = Number(*n, path + ".default");
    if (const toml::node* n = t.get("rate_default")) dq.default_value = Number(*n, path + ".rate_default");
    if (const toml::node* n = t.get("description")) q.description = String(*n, path + ".description", "leg angle");
    dq.description = t.get("rate_description") ? String(*t.get("rate_description"), path + ".rate_description", "rate")
                                               : "rate of " + q.name;
    qs.push_back(q);
    dqs.push_back(dq);
  }
  for (auto& q : qs) ys.push_back(q), roles.push_back("q"), rate_nodes.push_back(nullptr);
  for (auto& dq : dqs) ys.push_back(dq), roles.push_back("dq"), rate_nodes.push_back(nullptr);
  const auto stables = Tables(root, "states");
  for (size_t i = 0; i < stables.size(); ++i) {
    const toml::table& t = *stables[i];
    const std::string path = "states[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "rate", "default", "unit", "description"});
    Variable v;
    v.name = Name(Required(t, path, "name", "give the state a name"), path + ".name");
    Declare(v.name, t.get("name"), path + ".name");
    rate_nodes.push_back(&Required(t, path, "rate", "give its time derivative as an expression, e.g. rate = \"0\""));
    if (const toml::node* n = t.get("default")) v.default_value = Number(*n, path + ".default");
    v.unit = t.get("unit") ? String(*t.get("unit"), path + ".unit", "m") : "1";
    if (const toml::node* n = t.get("description")) v.description = String(*n, path + ".description", "foot position");
    ys.push_back(v);
    roles.push_back("state");
  }
  if (static_cast<int>(ys.size()) > modelfile_internal::kMaxStates) {
    Fail(&root, "states", "at most " + std::to_string(modelfile_internal::kMaxStates) + " continuous states are supported");
  }
  // An explicit order of the continuous states.
  std::vector<size_t> order(ys.size());
  for (size_t i = 0; i < ys.size(); ++i) order[i] = i;
  if (const toml::node* n = model_table_->get("state_order")) {
    const toml::array& a = Array(*n, "model.state_order", "list every continuous state once");
    if (a.size() != ys.size()) {
      Fail(n, "model.state_order", "lists " + std::to_string(a.size()) + " states but the model has " +
                                       std::to_string(ys.size()) + "; list every coordinate, rate and state once");
    }
    std::vector<char> used(ys.size(), 0);
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string key = "model.state_order[" + std::to_string(k) + "]";
      const std::string s = String(a[k], key, "theta");
      size_t found = ys.size();
      for (size_t i = 0; i < ys.size(); ++i) {
        if (ys[i].name == s) found = i;
      }
      if (found == ys.size()) {
        std::vector<std::string> names;
        for (const auto& v : ys) names.push_back(v.name);
        Fail(&a[k], key, "'" + s + "' is not a continuous state; known: " + JoinNames(names));
      }
      if (used[found]) Fail(&a[k], key, "'" + s + "' is listed twice; list each state once");
      used[found] = 1;
      order[k] = found;
    }
  }
  std::vector<Variable> yv;
  for (size_t k : order) yv.push_back(ys[k]);
  ReadExcitationParameters(root, &p);
  eq_.y = Layout("continuous state", yv);
  eq_.z = Layout("discrete state", z);
  eq_.p = Layout("parameter", p);
  eq_.nq = static_cast<int>(qs.size());
  for (const auto& q : qs) eq_.q_state.push_back(*eq_.y.Find(q.name));
  for (const auto& dq : dqs) eq_.dq_state.push_back(*eq_.y.Find(dq.name));
  for (int i = 0; i < eq_.y.size(); ++i) {
    const int idx = i;
    resolvable_[eq_.y[i].name] = [this, idx] { return g().Input(eq_.InputOfY(idx)); };
  }
  for (int i = 0; i < eq_.z.size(); ++i) {
    const int idx = i;
    resolvable_[eq_.z[i].name] = [this, idx] { return g().Input(eq_.InputOfZ(idx)); };
  }
  for (int i = 0; i < eq_.p.size(); ++i) {
    const int idx = i;
    resolvable_[eq_.p[i].name] = [this, idx] { return g().Input(eq_.InputOfP(idx)); };
  }
  for (int i = 0; i < eq_.nq; ++i) {
    q_in_.push_back(g().Input(eq_.InputOfY(eq_.q_state[static_cast<size_t>(i)])));
    dq_in_.push_back(g().Input(eq_.InputOfY(eq_.dq_state[static_cast<size_t>(i)])));
  }
  // Rates of the other states, parsed once every name is known (ReadBodiesAndForces).
  eq_.rate.assign(static_cast<size_t>(eq_.y.size()), -1);
  for (size_t k = 0; k < ys.size(); ++k) {
    if (roles[k] == "state") {
      pending_rates_.push_back({*eq_.y.Find(ys[k].name), rate_nodes[k],
                                "states[" + std::to_string(k - 2 * qs.size()) + "].rate"});
    }
    if (roles[k] == "q") {
      // dq/dt = the rate.
      const size_t qi = k;
      eq_.rate[static_cast<size_t>(*eq_.y.Find(ys[qi].name))] = dq_in_[qi];
    }
  }
}

modelfile_internal::ReaderHooks Reader::Hooks() {
  modelfile_internal::ReaderHooks hooks;
  hooks.expr = [this](const toml::node& n, const std::string& key) { return Expr(n, key); };
  hooks.name = [this](const toml::node& n, const std::string& key) { return Name(n, key); };
  hooks.string = [this](const toml::node& n, const std::string& key, const std::string& example) {
    return String(n, key, example);
  };
  hooks.check_keys = [this](const toml::table& t, const std::string& path, const std::vector<std::string>& allowed) {
    CheckKeys(t, path, allowed);
  };
  hooks.tables = [this](const toml::table& r, const std::string& key) { return Tables(r, key); };
  hooks.pair = [this](const toml::node& n, const std::string& key) { return Pair(n, key); };
  hooks.declare = [this](const std::string& name, const toml::node* where, const std::string& key) {
    Declare(name, where, key);
  };
  return hooks;
}

modelfile_internal::DrawingSources Reader::DrawingNames() {
  modelfile_internal::DrawingSources d;
  d.point = [this](const std::string& name, int* x, int* y) {
    if (const auto it = points_.find(name); it != points_.end()) {
      *x = ResolveLazy(&it->second.first);
      *y = ResolveLazy(&it->second.second);
    } else if (const auto c = contact_geometry_.find(name); c != contact_geometry_.end()) {
      *x = c->second[0], *y = c->second[1];
    } else if (const auto b = body_centres_.find(name); b != body_centres_.end()) {
      *x = b->second.first, *y = b->second.second;
    } else if (resolvable_.count(name + ".angle")) {  // a link: its origin
      *x = Resolve(name + ".x"), *y = Resolve(name + ".y");
    } else {
      return false;
    }
    return true;
  };
  d.contact = [this](const std::string& name, int* x, int* y, int* angle, int* radius) {
    const auto c = contact_geometry_.find(name);
    if (c == contact_geometry_.end()) return false;
    *x = c->second[0], *y = c->second[1], *angle = c->second[2], *radius = c->second[3];
    return true;
  };
  d.spring = [this](const std::string& name, int* ax, int* ay, int* bx, int* by) {
    const auto s = spring_ends_.find(name);
    if (s == spring_ends_.end()) return false;
    *ax = s->second[0], *ay = s->second[1], *bx = s->second[2], *by = s->second[3];
    return true;
  };
  std::set<std::string> names;
  for (const auto& [n, l] : points_) names.insert(n);
  for (const auto& [n, c] : contact_geometry_) names.insert(n);
  for (const auto& [n, b] : body_centres_) names.insert(n);
  for (const std::string& n : tree_.LinkNames()) names.insert(n);
  d.known_points = names.empty() ? "none" : JoinNames(std::vector<std::string>(names.begin(), names.end()));
  return d;
}

void Reader::ReadJoints(const toml::table& root) {
  tree_.Read(root, file_, eq_, &g(), Hooks());
  // A link's frame in expressions: LINK.x, LINK.y (its origin) and LINK.angle.
  for (const std::string& link : tree_.LinkNames()) {
    resolvable_[link + ".x"] = [this, link] { return tree_.FrameOf(link).x; };
    resolvable_[link + ".y"] = [this, link] { return tree_.FrameOf(link).y; };
    resolvable_[link + ".angle"] = [this, link] { return tree_.FrameOf(link).angle; };
  }
}

void Reader::ReadNamedExpressions(const toml::table& root) {
  if (const toml::node* n = root.get("definitions")) {
    const toml::table& t = Table(*n, "definitions");
    for (auto&& [k, node] : t) {
      const std::string name(k.str());
      const std::string key = "definitions." + name;
      if (!ValidIdentifier(name) || ReservedNames().count(name)) {
        Fail(&node, key, "'" + name + "' is not a valid definition name; use letters, digits "
                         "and '_' (not t, pi, duration, start, end or a function name)");
      }
      Declare(name, &node, key);
      definitions_[name] = Lazy{&node, key};
      Lazy* l = &definitions_[name];
      resolvable_[name] = [this, l] { return ResolveLazy(l); };
    }
  }
  if (const toml::node* n = root.get("points")) {
    const toml::table& t = Table(*n, "points");
    for (auto&& [k, node] : t) {
      const std::string name(k.str());
      const std::string key = "points." + name;
      if (!ValidIdentifier(name) || ReservedNames().count(name)) {
        Fail(&node, key, "'" + name + "' is not a valid point name; use letters, digits and '_'");
      }
      Declare(name, &node, key);
      if (const toml::table* on_link = node.as_table()) {
        // A point in a link's frame: { link = "NAME", at = ["x", "y"] }.
        CheckKeys(*on_link, key, {"link", "at"});
        const toml::node* link = on_link->get("link");
        if (link == nullptr) Fail(&node, key + ".link", "missing; write " + name + " = { link = \"NAME\", at = [\"x\", \"y\"] }");
        const toml::node* at = on_link->get("at");
        auto placed = std::make_shared<std::pair<int, int>>(-1, -1);
        const auto place = [this, link, at, key, placed] {
          if (placed->first < 0) {
            const auto p = tree_.Place(*link, at, key);
            *placed = {p.x, p.y};
          }
          return *placed;
        };
        Lazy lx{&node, key + "[0]"}, ly{&node, key + "[1]"};
        lx.compute = [place] { return place().first; };
        ly.compute = [place] { return place().second; };
        points_[name] = {lx, ly};
      } else {
        const auto [px, py] = Pair(node, key);
        points_[name] = {Lazy{px, key + "[0]"}, Lazy{py, key + "[1]"}};
      }
      Lazy* lx = &points_[name].first;
      Lazy* ly = &points_[name].second;
      resolvable_[name + ".x"] = [this, lx] { return ResolveLazy(lx); };
      resolvable_[name + ".y"] = [this, ly] { return ResolveLazy(ly); };
    }
  }
}

void Reader::ReadContacts(const toml::table& root) {
  const auto tables = Tables(root, "contacts");
  if (static_cast<int>(tables.size()) > modelfile_internal::kMaxContacts) {
    Fail(root.get("contacts"), "contacts", "at most " + std::to_string(modelfile_internal::kMaxContacts) +
                                               " contacts are supported");
  }
  const int n = eq_.nq;
  for (size_t i = 0; i < tables.size(); ++i) {
    const toml::table& t = *tables[i];
    const std::string path = "contacts[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "point", "position", "link", "at", "angle", "radius", "closed",
                        "description"});
    const std::string name = Name(Required(t, path, "name", "give the contact a name"), path + ".name");
    for (const std::string& c : contact_names_) {
      if (c == name) Fail(t.get("name"), path + ".name", "contact '" + name + "' is declared twice; give each contact its own name");
    }
    if (declared_.count(name + ".x")) Fail(t.get("name"), path + ".name", "the name '" + name + "' is taken");
    for (const std::string& link : tree_.LinkNames()) {
      if (link == name) Fail(t.get("name"), path + ".name", "'" + name + "' names a link of [[joints]]; give the contact another name");
    }
    int link_angle = -1;
    const std::pair<int, int> centre = Place(t, path, &link_angle);
    const int cx = centre.first, cy = centre.second;  // named: lambdas capture them below
    const int angle = PlacedAngle(t, path, link_angle);
    const int radius = ExprOr(t, path, "radius", 0);
    contact_names_.push_back(name);
    contact_geometry_[name] = {cx, cy, angle, radius};
    const int height = g().Sub(cy, radius);
    resolvable_[name + ".x"] = [cx] { return cx; };
    resolvable_[name + ".height"] = [height] { return height; };
    for (int row = 0; row < 2; ++row) {
      int velocity = g().Constant(0);  // of the contact point, J dq
      for (int c = 0; c < n; ++c) {
        const int q = eq_.InputOfY(eq_.q_state[static_cast<size_t>(c)]);
        int d = g().Derivative(row == 0 ? cx : cy, q);
        // A rolling disk's contact point moves with the centre plus omega x (0, -r).
        if (row == 0) d = g().Add(d, g().Mul(radius, g().Derivative(angle, q)));
        eq_.contact_jacobian.push_back(d);
        velocity = g().Add(velocity, g().Mul(d, dq_in_[static_cast<size_t>(c)]));
      }
      // dJ/dt dq = sum_k d(J dq)/dq_k dq_k.
      int bias = g().Constant(0);
      for (int k = 0; k < n; ++k) {
        const int q = eq_.InputOfY(eq_.q_state[static_cast<size_t>(k)]);
        bias = g().Add(bias, g().Mul(g().Derivative(velocity, q), dq_in_[static_cast<size_t>(k)]));
      }
      eq_.contact_bias.push_back(bias);
    }
    // Held closed by the discrete state: an expression of discrete states and parameters.
    int closed = g().Constant(0);
    if (const toml::node* c = t.get("closed")) {
      closed = Expr(*c, path + ".closed");
      for (int s = -1; s < eq_.y.size(); ++s) {
        if (g().DependsOn(closed, s < 0 ? 0 : eq_.InputOfY(s))) {
          Fail(c, path + ".closed", "may depend on discrete states and parameters only, not on '" +
                                        (s < 0 ? std::string("t") : eq_.y[s].name) +
                                        "'; write it as e.g. closed = \"phase == 1\"");
        }
      }
      eq_.any_closed_given = true;
    }
    eq_.contact_closed.push_back(closed);
    eq_.contact_closed_given.push_back(t.get("closed") != nullptr);
  }
  eq_.nc = static_cast<int>(contact_names_.size());
  // A contact's ground force (event guards only: the lift-off of a held contact) and whether it
  // is closed (in a jump map: after the jump's impact).
  for (size_t i = 0; i < contact_names_.size(); ++i) {
    const int c = static_cast<int>(i);
    for (int row = 0; row < 2; ++row) {
      resolvable_[contact_names_[i] + (row == 0 ? ".force_x" : ".force_y")] = [this, c, row] {
        return force_names_ ? g().Input(eq_.InputOfForce(c, row)) : -1;
      };
    }
    resolvable_[contact_names_[i] + ".closed"] = [this, c] { return g().Input(eq_.InputOfClosed(c)); };
  }
}

void Reader::ReadBodiesAndForces(const toml::table& root) {
  const int n = eq_.nq;
  Graph& G = g();
  const auto [gxn, gyn] = Pair(*gravity_, "model.gravity");
  const int gx = Expr(*gxn, "model.gravity[0]");
  const int gy = Expr(*gyn, "model.gravity[1]");
  std::vector<int> M(static_cast<size_t>(n * n), G.Constant(0));
  std::vector<int> h(static_cast<size_t>(n), G.Constant(0));
  std::vector<int> S(static_cast<size_t>(2 * n), G.Constant(0));
  int total_mass = G.Constant(0);
  int kinetic = G.Constant(0), potential = G.Constant(0);
  const auto qin = [&](int i) { return eq_.InputOfY(eq_.q_state[static_cast<size_t>(i)]); };
  // The velocity of a quantity x(q) and its velocity-product acceleration dq^T (d^2x/dq^2) dq.
  const auto jacobian = [&](int x) {
    std::vector<int> J(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) J[static_cast<size_t>(i)] = G.Derivative(x, qin(i));
    return J;
  };
  const auto velocity = [&](const std::vector<int>& J) {
    int v = G.Constant(0);
    for (int i = 0; i < n; ++i) v = G.Add(v, G.Mul(J[static_cast<size_t>(i)], dq_in_[static_cast<size_t>(i)]));
    return v;
  };
  const auto bias = [&](int v) {
    int a = G.Constant(0);
    for (int k = 0; k < n; ++k) a = G.Add(a, G.Mul(G.Derivative(v, qin(k)), dq_in_[static_cast<size_t>(k)]));
    return a;
  };
  const auto tables = Tables(root, "bodies");
  if (tables.empty()) {
    Fail(&root, "bodies", "the model has no bodies; add a [[bodies]] table with name, mass and "
                          "position for each rigid body");
  }
  std::set<std::string> body_names;
  for (size_t b = 0; b < tables.size(); ++b) {
    const toml::table& t = *tables[b];
    const std::string path = "bodies[" + std::to_string(b) + "]";
    CheckKeys(t, path, {"name", "mass", "inertia", "point", "position", "link", "at", "angle", "description"});
    const std::string name = Name(Required(t, path, "name", "give the body a name"), path + ".name");
    if (!body_names.insert(name).second) {
      Fail(t.get("name"), path + ".name", "body '" + name + "' is declared twice; give each body its own name");
    }
    const int m = Expr(Required(t, path, "mass", "give the body's mass, e.g. mass = \"m\" (a massless "
                                                 "part is not a body: leave it out)"),
                       path + ".mass");
    const int I = ExprOr(t, path, "inertia", 0);
    for (int k : {m, I}) {
      for (int i = 0; i < eq_.y.size(); ++i) {
        if (G.DependsOn(k, eq_.InputOfY(i))) {
          Fail(&t, path, "mass and inertia may depend on parameters only, not on the state '" +
                             eq_.y[i].name + "'; write it in terms of parameters");
        }
      }
    }
    int link_angle = -1;
    const auto [x, y] = Place(t, path, &link_angle);
    const int th = PlacedAngle(t, path, link_angle);
    body_centres_[name] = {x, y};
    const std::vector<int> Jx = jacobian(x), Jy = jacobian(y), Jt = jacobian(th);
    const int vx = velocity(Jx), vy = velocity(Jy), w = velocity(Jt);
    const int ax = bias(vx), ay = bias(vy), at = bias(w);
    const int fx = G.Mul(m, G.Sub(gx, ax)), fy = G.Mul(m, G.Sub(gy, ay));
    for (int r = 0; r < n; ++r) {
      const size_t ur = static_cast<size_t>(r);
      h[ur] = G.Add(h[ur], G.Sub(G.Add(G.Mul(Jx[ur], fx), G.Mul(Jy[ur], fy)), G.Mul(I, G.Mul(Jt[ur], at))));
      for (int c = 0; c < n; ++c) {
        const size_t uc = static_cast<size_t>(c);
        const int term = G.Add(G.Mul(m, G.Add(G.Mul(Jx[ur], Jx[uc]), G.Mul(Jy[ur], Jy[uc]))),
                               G.Mul(I, G.Mul(Jt[ur], Jt[uc])));
        M[ur * static_cast<size_t>(n) + uc] = G.Add(M[ur * static_cast<size_t>(n) + uc], term);
      }
      S[ur] = G.Add(S[ur], G.Mul(m, Jx[ur]));
      S[static_cast<size_t>(n) + ur] = G.Add(S[static_cast<size_t>(n) + ur], G.Mul(m, Jy[ur]));
    }
    total_mass = G.Add(total_mass, m);
    kinetic = G.Add(kinetic, G.Mul(G.Constant(0.5), G.Add(G.Mul(m, G.Add(G.Mul(vx, vx), G.Mul(vy, vy))),
                                                          G.Mul(I, G.Mul(w, w)))));
    potential = G.Sub(potential, G.Mul(m, G.Add(G.Mul(gx, x), G.Mul(gy, y))));
  }
  // A potential: its negative gradient is a generalized force.
  if (potential_ != nullptr) {
    const int V = Expr(*potential_, "model.potential");
    for (int r = 0; r < n; ++r) h[static_cast<size_t>(r)] = G.Sub(h[static_cast<size_t>(r)], G.Derivative(V, qin(r)));
    potential = G.Add(potential, V);
  }
  // Springs between two points: force k (L - L0) + c dL/dt along the line, while `active`.
  const auto springs = Tables(root, "springs");
  for (size_t s = 0; s < springs.size(); ++s) {
    const toml::table& t = *springs[s];
    const std::string path = "springs[" + std::to_string(s) + "]";
    CheckKeys(t, path, {"name", "from", "to", "stiffness", "rest_length", "damping", "active", "description"});
    const std::string spring_name = Name(Required(t, path, "name", "give the spring a name"), path + ".name");
    const auto point = [&](const char* key) {
      const std::string pn = String(Required(t, path, key, std::string("name the point it attaches to, e.g. ") + key + " = \"hip\""),
                                    path + "." + key, "hip");
      const auto it = points_.find(pn);
      if (it == points_.end()) {
        Fail(t.get(key), path + "." + key, "there is no point '" + pn + "'; declare it under [points] or fix its spelling");
      }
      return std::make_pair(ResolveLazy(&it->second.first), ResolveLazy(&it->second.second));
    };
    const auto a = point("from");
    const auto b = point("to");
    spring_ends_[spring_name] = {a.first, a.second, b.first, b.second};
    const int k = Expr(Required(t, path, "stiffness", "give its stiffness, e.g. stiffness = \"k\""), path + ".stiffness");
    const int L0 = Expr(Required(t, path, "rest_length", "give its rest length, e.g. rest_length = \"L0\""), path + ".rest_length");
    const int c = ExprOr(t, path, "damping", 0);
    const int on = ExprOr(t, path, "active", 1);
    const int dx = G.Sub(b.first, a.first), dy = G.Sub(b.second, a.second);
    const int L = G.Make(Op::kSqrt, G.Add(G.Mul(dx, dx), G.Mul(dy, dy)));
    const std::vector<int> JL = jacobian(L);
    const int Ldot = velocity(JL);
    const int stretch = G.Sub(L, L0);
    const int force = G.Mul(on, G.Add(G.Mul(k, stretch), G.Mul(c, Ldot)));
    for (int r = 0; r < n; ++r) h[static_cast<size_t>(r)] = G.Sub(h[static_cast<size_t>(r)], G.Mul(force, JL[static_cast<size_t>(r)]));
    potential = G.Add(potential, G.Mul(on, G.Mul(G.Constant(0.5), G.Mul(k, G.Mul(stretch, stretch)))));
  }
  // Generalized forces by coordinate.
  if (const toml::node* f = root.get("forces")) {
    const toml::table& t = Table(*f, "forces");
    for (auto&& [kk, node] : t) {
      const std::string name(kk.str());
      const std::string key = "forces." + name;
      int coordinate = -1;
      for (int i = 0; i < n; ++i) {
        if (eq_.y[eq_.q_state[static_cast<size_t>(i)]].name == name) coordinate = i;
      }
      if (coordinate < 0) {
        std::vector<std::string> names;
        for (int i = 0; i < n; ++i) names.push_back(eq_.y[eq_.q_state[static_cast<size_t>(i)]].name);
        Fail(&node, key, "'" + name + "' is not a coordinate; a generalized force acts on one of: " + JoinNames(names));
      }
      h[static_cast<size_t>(coordinate)] = G.Add(h[static_cast<size_t>(coordinate)], Expr(node, key));
    }
  }
  AddActuators(&h, &potential);
  eq_.mass_matrix = M;
  eq_.forces = h;
  eq_.translation_jacobian = S;
  eq_.total_mass = total_mass;
  eq_.energy = G.Add(kinetic, potential);
  for (const PendingRate& r : pending_rates_) eq_.rate[static_cast<size_t>(r.state)] = Expr(*r.node, r.key);
}

void Reader::ReadEvents(const toml::table& root) {
  const auto tables = Tables(root, "events");
  bool any_end = false;
  for (size_t e = 0; e < tables.size(); ++e) {
    const toml::table& t = *tables[e];
    const std::string path = "events[" + std::to_string(e) + "]";
    CheckKeys(t, path, {"name", "description", "guard", "direction", "active", "priority", "impact",
                        "held", "complementarity", "ends_stride", "jump"});
    EventSpec spec;
    spec.name = Name(Required(t, path, "name", "give the event a name"), path + ".name");
    for (const EventSpec& prev : eq_.events) {
      if (prev.name == spec.name) Fail(t.get("name"), path + ".name", "event '" + spec.name + "' is declared twice; give each event its own name");
    }
    if (const toml::node* n = t.get("description")) spec.description = String(*n, path + ".description", "heelstrike");
    if (const toml::node* n = t.get("direction")) {
      const std::string d = String(*n, path + ".direction", "rising");
      if (const std::optional<Direction> dir = kDirections.Find(d)) {
        spec.direction = *dir;
      } else {
        // "use "rising", "falling" or "either"", the table's names in its order.
        const std::vector<std::string> names = kDirections.Names();
        std::string use;
        for (size_t i = 0; i < names.size(); ++i) {
          use += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("\"" + names[i] + "\"");
        }
        Fail(n, path + ".direction", "unknown direction '" + d + "'; use " + use);
      }
    }
    if (const toml::node* n = t.get("priority")) {
      const auto* i = n->as_integer();
      if (i == nullptr || i->get() < -1000 || i->get() > 1000) Fail(n, path + ".priority", "must be an integer in [-1000, 1000]");
      spec.priority = static_cast<int>(i->get());
    }
    force_names_ = true;
    eq_.guard.push_back(Expr(Required(t, path, "guard", "give the event function, e.g. guard = \"theta_st + theta_sw\""), path + ".guard"));
    force_names_ = false;
    for (int c = 0; c < eq_.nc; ++c) {
      for (int row = 0; row < 2; ++row) eq_.guards_use_forces |= g().DependsOn(eq_.guard.back(), eq_.InputOfForce(c, row));
    }
    eq_.active.push_back(ExprOr(t, path, "active", 1));
    ModelEquations::Jump jump;
    jump.impact.striking = ContactList(t, path, "impact");
    jump.impact.held = ContactList(t, path, "held");
    jump.impact.present = !jump.impact.striking.empty() || !jump.impact.held.empty();
    for (int c : jump.impact.held) {
      for (int s : jump.impact.striking) {
        if (c == s) Fail(t.get("held"), path + ".held", "contact '" + contact_names_[static_cast<size_t>(c)] + "' both strikes and is held; list it once");
      }
    }
    if (const toml::node* n = t.get("complementarity")) {
      jump.impact.complementarity = Bool(*n, path + ".complementarity");
      if (jump.impact.held.empty()) {
        Fail(n, path + ".complementarity", "it applies to the contacts in `held`, and this event "
                                           "holds none; list them in `held` or remove the key");
      }
    }
    if (const toml::node* n = t.get("ends_stride")) jump.ends_stride = Bool(*n, path + ".ends_stride");
    any_end |= jump.ends_stride;
    if (const toml::node* n = t.get("jump")) {
      const toml::table& jt = Table(*n, path + ".jump");
      for (auto&& [kk, node] : jt) {
        const std::string name(kk.str());
        const std::string key = path + ".jump." + name;
        if (const auto i = eq_.y.Find(name)) {
          jump.y_assign.push_back({*i, Expr(node, key)});
        } else if (const auto iz = eq_.z.Find(name)) {
          jump.z_assign.push_back({*iz, Expr(node, key)});
        } else {
          Fail(&node, key, "'" + name + "' is not a state; a jump assigns continuous states (" +
                               JoinNames(eq_.y.Names()) + ") or discrete states" +
                               (eq_.z.empty() ? "" : " (" + JoinNames(eq_.z.Names()) + ")") +
                               "; assign one of those or fix the spelling");
        }
      }
    }
    eq_.events.push_back(spec);
    eq_.jumps.push_back(std::move(jump));
  }
  if (!any_end) {
    Fail(root.get("events"), "events", "no event ends the stride; set ends_stride = true on the "
                                       "event after which the Poincare section lies");
  }
}

void Reader::ReadSection(const toml::table& root) {
  const toml::node* n = root.get("section");
  toml::table empty;
  const toml::table& t = n != nullptr ? Table(*n, "section") : empty;
  CheckKeys(t, "section", {"description", "free", "periodic", "fixed", "dependent"});
  SectionSpec& s = eq_.section;
  if (const toml::node* d = t.get("description")) s.description = String(*d, "section.description", "just after heelstrike");
  s.fixed = StateList(t, "section", "fixed");
  if (const toml::node* d = t.get("dependent")) {
    const toml::table& dt = Table(*d, "section.dependent");
    for (auto&& [kk, node] : dt) {
      const std::string name(kk.str());
      const std::string key = "section.dependent." + name;
      const auto i = eq_.y.Find(name);
      if (!i) Fail(&node, key, "'" + name + "' is not a continuous state; known: " + JoinNames(eq_.y.Names()));
      s.dependent.push_back(name);
      eq_.dependent.push_back({*i, Expr(node, key)});
    }
    for (const auto& [state, node] : eq_.dependent) {
      for (const auto& [other, unused] : eq_.dependent) {
        if (g().DependsOn(node, eq_.InputOfY(other))) {
          const std::string& a = eq_.y[state].name;
          const std::string& b = eq_.y[other].name;
          Fail(dt.get(a), "section.dependent." + a,
               a == b ? "the dependent coordinate '" + a + "' is given in terms of itself; write it in terms of the free coordinates"
                      : "depends on '" + b + "', another dependent coordinate; write it in terms of the other coordinates");
        }
      }
    }
  }
  const auto excluded = [&](const std::string& name) {
    for (const std::string& f : s.fixed) {
      if (f == name) return true;
    }
    for (const std::string& d : s.dependent) {
      if (d == name) return true;
    }
    return false;
  };
  std::vector<std::string> rest;
  for (const std::string& name : eq_.y.Names()) {
    if (!excluded(name)) rest.push_back(name);
  }
  s.free = t.get("free") ? StateList(t, "section", "free") : rest;
  s.periodic = t.get("periodic") ? StateList(t, "section", "periodic") : rest;
  for (const char* list : {"free", "periodic"}) {
    for (const std::string& name : list[0] == 'f' ? s.free : s.periodic) {
      if (excluded(name)) {
        Fail(t.get(list), std::string("section.") + list,
             "'" + name + "' is fixed or dependent and cannot also be " + list);
      }
    }
  }
}

void Reader::ReadOutputs(const toml::table& root) {
  stride_names_ = true;
  const auto tables = Tables(root, "outputs");
  std::set<std::string> sums = {"stride_time"};
  for (size_t o = 0; o < tables.size(); ++o) {
    const toml::table& t = *tables[o];
    const std::string path = "outputs[" + std::to_string(o) + "]";
    CheckKeys(t, path, {"name", "unit", "description", "value", "ratio", "positive_denominator"});
    OutputSpec spec;
    spec.name = Name(Required(t, path, "name", "give the output a name"), path + ".name");
    if (spec.name == "stride_time" || sums.count(spec.name)) {
      Fail(t.get("name"), path + ".name", "output '" + spec.name + "' is declared twice (stride_time is always declared); rename it");
    }
    for (const OutputSpec& prev : eq_.outputs) {
      if (prev.name == spec.name) Fail(t.get("name"), path + ".name", "output '" + spec.name + "' is declared twice; rename it");
    }
    spec.unit = t.get("unit") ? String(*t.get("unit"), path + ".unit", "m") : "1";
    if (const toml::node* n = t.get("description")) spec.description = String(*n, path + ".description", "step length");
    const toml::node* value = t.get("value");
    const toml::node* ratio = t.get("ratio");
    if ((value == nullptr) == (ratio == nullptr)) {
      Fail(&t, path, "give exactly one of value = \"expression\" (summed over the strides) and "
                     "ratio = [\"numerator\", \"denominator\"] (two summed outputs)");
    }
    if (value != nullptr) {
      spec.combine = OutputSpec::Combine::kSum;
      eq_.output_values.push_back(Expr(*value, path + ".value"));
      sums.insert(spec.name);
    } else {
      spec.combine = OutputSpec::Combine::kRatio;
      const auto [a, b] = Pair(*ratio, path + ".ratio");
      spec.numerator = String(*a, path + ".ratio[0]", "step_length");
      spec.denominator = String(*b, path + ".ratio[1]", "stride_time");
      for (const auto* part : {&spec.numerator, &spec.denominator}) {
        if (!sums.count(*part)) {
          Fail(ratio, path + ".ratio", "'" + *part + "' is not a summed output declared before this one; known: " +
                                           JoinNames(std::vector<std::string>(sums.begin(), sums.end())));
        }
      }
      if (const toml::node* n = t.get("positive_denominator")) spec.positive_denominator = Bool(*n, path + ".positive_denominator");
    }
    eq_.outputs.push_back(spec);
  }
  stride_names_ = false;
}

// ---- Fourier excitation and actuators ----

// [excitation]: the coefficients of FourierExcitation (hybridgait/core/excitation.h) as parameters
// after those of [[parameters]], with the built-in models' names (strideFreq, sin<a>_k, cos<a>_k,
// <a>_offset), so --set, --vary and studies address them the same way.
void Reader::ReadExcitationParameters(const toml::table& root, std::vector<Variable>* p) {
  const toml::node* n = root.get("excitation");
  if (n == nullptr) return;
  const toml::table& t = Table(*n, "excitation");
  excitation_ = &t;
  CheckKeys(t, "excitation", {"clock", "frequency", "frequency_default", "frequency_unit", "harmonics", "actuators"});
  Required(t, "excitation", "clock", "give the excitation clock, e.g. clock = \"time\" (a state the stride end resets) or \"t\"");
  const std::string freq = t.get("frequency") ? Name(*t.get("frequency"), "excitation.frequency") : "strideFreq";
  const double fdefault = t.get("frequency_default") ? Number(*t.get("frequency_default"), "excitation.frequency_default") : 1.0;
  if (!(fdefault > 0)) Fail(t.get("frequency_default"), "excitation.frequency_default", "must be positive; give the stride frequency");
  const std::string funit = t.get("frequency_unit") ? String(*t.get("frequency_unit"), "excitation.frequency_unit", "1/s") : "1/time";
  const toml::node& hn = Required(t, "excitation", "harmonics", "give the number of harmonics, e.g. harmonics = 10");
  const auto* hi = hn.as_integer();
  if (hi == nullptr || hi->get() < 1 || hi->get() > 50) Fail(&hn, "excitation.harmonics", "must be an integer from 1 to 50");
  const int harmonics = static_cast<int>(hi->get());
  const auto tables = Tables(t, "actuators");
  if (tables.empty()) Fail(&t, "excitation.actuators", "missing; add an [[excitation.actuators]] table with name = \"...\" for each excited motor");
  std::vector<FourierExcitation::Actuator> acts;
  for (size_t i = 0; i < tables.size(); ++i) {
    const toml::table& a = *tables[i];
    const std::string path = "excitation.actuators[" + std::to_string(i) + "]";
    CheckKeys(a, path, {"name", "unit", "sin", "cos", "offset"});
    FourierExcitation::Actuator act;
    act.name = Name(Required(a, path, "name", "give the motor a name, e.g. name = \"hip\""), path + ".name");
    for (const std::string& prev : excitation_names_) {
      if (prev == act.name) Fail(a.get("name"), path + ".name", "motor '" + act.name + "' is declared twice; give each its own name");
    }
    act.unit = a.get("unit") ? String(*a.get("unit"), path + ".unit", "rad") : "1";
    for (const char* kind : {"sin", "cos"}) {
      std::vector<double>& d = kind[0] == 's' ? act.sin_defaults : act.cos_defaults;
      const toml::node* list = a.get(kind);
      if (list == nullptr) continue;
      const std::string key = path + "." + kind;
      const toml::array& arr = Array(*list, key, std::string("write the defaults of the first harmonics, e.g. ") + kind + " = [0.1, 0.02]");
      if (static_cast<int>(arr.size()) > harmonics) Fail(list, key, "has more entries than harmonics; give at most " + std::to_string(harmonics));
      for (size_t k = 0; k < arr.size(); ++k) d.push_back(Number(arr[k], key + "[" + std::to_string(k) + "]"));
    }
    if (const toml::node* o = a.get("offset")) {
      act.has_offset = true;
      act.offset_default = Number(*o, path + ".offset");
    }
    excitation_names_.push_back(act.name);
    acts.push_back(std::move(act));
  }
  const FourierExcitation exc(acts, harmonics, static_cast<int>(p->size()), freq, fdefault, funit);
  excitation_frequency_ = static_cast<int>(p->size());
  for (Variable& v : exc.Parameters()) {
    Declare(v.name, excitation_, "excitation (parameter " + v.name + ")");
    p->push_back(std::move(v));
  }
  // The coefficients' indices, in Parameters()' order.
  int next = excitation_frequency_ + 1;
  for (const FourierExcitation::Actuator& a : acts) {
    modelfile_internal::FourierActuatorNodes nodes;
    if (a.has_offset) nodes.offset = next++;
    for (int k = 0; k < harmonics; ++k) nodes.sin_k.push_back(next++);
    for (int k = 0; k < harmonics; ++k) nodes.cos_k.push_back(next++);
    excitation_inputs_.push_back(std::move(nodes));
  }
  for (const std::string& a : excitation_names_) {
    Declare("u_" + a, excitation_, "excitation (motor position u_" + a + ")");
    Declare("du_" + a, excitation_, "excitation (motor rate du_" + a + ")");
  }
}

// The motor positions u_<a> and rates du_<a> (with respect to the clock) as names.
void Reader::ReadExcitation() {
  if (excitation_ == nullptr) return;
  const int clock = Expr(*excitation_->get("clock"), "excitation.clock");
  std::vector<modelfile_internal::FourierActuatorNodes> inputs = excitation_inputs_;
  for (auto& a : inputs) {
    if (a.offset >= 0) a.offset = g().Input(eq_.InputOfP(a.offset));
    for (int& k : a.sin_k) k = g().Input(eq_.InputOfP(k));
    for (int& k : a.cos_k) k = g().Input(eq_.InputOfP(k));
  }
  const modelfile_internal::FourierNodes f =
      modelfile_internal::MakeFourierNodes(&g(), clock, g().Input(eq_.InputOfP(excitation_frequency_)), inputs);
  for (size_t i = 0; i < excitation_names_.size(); ++i) {
    const int u = f.u[i], du = f.du[i];
    resolvable_["u_" + excitation_names_[i]] = [u] { return u; };
    resolvable_["du_" + excitation_names_[i]] = [du] { return du; };
  }
}

// [[actuators]]: a generalized force on a coordinate (e.g. a series-elastic actuator driven by
// the excitation), its mechanical power <name>.power = force * motor_rate and an optional stored
// energy (added to the model's mechanical energy, not to the forces).
void Reader::ReadActuators(const toml::table& root) {
  const auto tables = Tables(root, "actuators");
  for (size_t i = 0; i < tables.size(); ++i) {
    const toml::table& t = *tables[i];
    const std::string path = "actuators[" + std::to_string(i) + "]";
    CheckKeys(t, path, {"name", "coordinate", "force", "motor_rate", "energy", "description"});
    const std::string name = Name(Required(t, path, "name", "give the actuator a name"), path + ".name");
    if (declared_.count(name + ".power")) {
      Fail(t.get("name"), path + ".name", "actuator '" + name + "' is declared twice; give each actuator its own name");
    }
    Actuator a;
    a.path = path;
    const toml::node& cn = Required(t, path, "coordinate", "name the coordinate it drives, e.g. coordinate = \"alpha\"");
    const std::string cname = String(cn, path + ".coordinate", "alpha");
    for (int c = 0; c < eq_.nq; ++c) {
      if (eq_.y[eq_.q_state[static_cast<size_t>(c)]].name == cname) a.coordinate = c;
    }
    if (a.coordinate < 0) {
      std::vector<std::string> names;
      for (int c = 0; c < eq_.nq; ++c) names.push_back(eq_.y[eq_.q_state[static_cast<size_t>(c)]].name);
      Fail(&cn, path + ".coordinate", "'" + cname + "' is not a coordinate; an actuator drives one of: " + JoinNames(names));
    }
    a.force = Lazy{&Required(t, path, "force", "give its generalized force, e.g. force = \"k*(u_hip - alpha)\""), path + ".force"};
    if (const toml::node* n = t.get("motor_rate")) a.motor_rate = Lazy{n, path + ".motor_rate"}, a.has_motor_rate = true;
    if (const toml::node* n = t.get("energy")) a.energy = Lazy{n, path + ".energy"}, a.has_energy = true;
    actuators_.push_back(a);
    declared_[name + ".power"] = path + ".name";
  }
  for (size_t i = 0; i < actuators_.size(); ++i) {
    const std::string name = tables[i]->get("name")->value_or(std::string());
    Actuator* a = &actuators_[i];
    resolvable_[name + ".power"] = [this, a] {
      if (!a->has_motor_rate) {
        Fail(a->force.node, a->path + ".motor_rate", "the actuator's power needs its motor rate; give motor_rate = \"du_...\"");
      }
      return g().Mul(ResolveLazy(&a->force), ResolveLazy(&a->motor_rate));
    };
  }
}

void Reader::AddActuators(std::vector<int>* h, int* energy) {
  for (Actuator& a : actuators_) {
    int& hc = (*h)[static_cast<size_t>(a.coordinate)];
    hc = g().Add(hc, ResolveLazy(&a.force));
    if (a.has_energy) *energy = g().Add(*energy, ResolveLazy(&a.energy));
  }
}

ModelEquations Reader::Read(std::string_view text) {
  toml::table root;
  try {
    root = toml::parse(text, file_);
  } catch (const toml::parse_error& e) {
    const int line = e.source().begin.line > 0 ? static_cast<int>(e.source().begin.line) : 1;
    throw InvalidArgument(OneLine(file_ + ":" + std::to_string(line) + ": key '': not a valid TOML file: " +
                                  std::string(e.description()) + "; fix the syntax"));
  }
  if (root.empty()) {
    Fail(nullptr, "model", "the model file is empty; write a [model] table, [[coordinates]], "
                           "[[bodies]] and [[events]] (docs/model_authors_guide.md, \"Model files\")");
  }
  CheckKeys(root, "", {"model", "parameters", "coordinates", "states", "discrete", "definitions",
                       "joints", "points", "bodies", "drawing", "conditions", "contacts",
                       "springs", "forces", "events", "section", "outputs", "excitation",
                       "actuators"});
  ReadModelTable(root);
  ReadLayouts(root);
  ReadExcitation();
  ReadJoints(root);
  ReadNamedExpressions(root);
  ReadActuators(root);
  ReadContacts(root);
  ReadBodiesAndForces(root);
  ReadEvents(root);
  ReadSection(root);
  ReadOutputs(root);
  // Definitions and points no expression uses are still checked.
  for (auto& [name, l] : definitions_) ResolveLazy(&l);
  for (auto& [name, pt] : points_) {
    ResolveLazy(&pt.first);
    ResolveLazy(&pt.second);
  }
  for (const std::string& link : tree_.LinkNames()) tree_.FrameOf(link);
  eq_.drawing = modelfile_internal::ReadDrawing(root, file_, &eq_, DrawingNames(), Hooks());
  modelfile_internal::ReadConditions(root, file_, &eq_, Hooks());
  const Eigen::VectorXd y0 = eq_.y.Defaults(), z0 = eq_.z.Defaults(), p0 = eq_.p.Defaults();
  if (!modelfile_internal::MassMatrixPositiveDefinite(eq_, y0.data(), z0.data(), p0.data())) {
    Fail(root.get("bodies"), "bodies", "the mass matrix is not positive definite at the default "
                                       "state and parameters; every coordinate must move some "
                                       "mass or inertia (check masses, inertias and positions)");
  }
  return std::move(eq_);
}

}  // namespace

}  // namespace hybridgait::modelfile

namespace hybridgait::modelfile_internal {

std::string ReadModelFileText(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  const bool exists = std::filesystem::exists(st);
  if (exists && !std::filesystem::is_regular_file(st)) {
    throw InvalidArgument(path + ": cannot read the model file: it is " +
                          (std::filesystem::is_directory(st) ? "a directory" : "not a regular file") +
                          "; give the path of a .toml model file");
  }
  std::ifstream in;
  if (exists) in.open(path, std::ios::binary);
  if (!in.is_open()) {
    throw InvalidArgument(path + ": cannot read the model file: " +
                          (exists ? "it is not readable (check its permissions)" : "it does not exist") +
                          "; give the path of a .toml model file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

ModelEquations ReadModelEquations(std::string_view text, const std::string& file_name) {
  modelfile::Reader reader(file_name);
  return reader.Read(text);
}

std::unique_ptr<HybridModel> MakeModelOfFile(ModelEquations equations, const std::string& file_name,
                                             const modelfile::GeneratedProgram* generated) {
  try {
    return MakeFileModel(std::move(equations), generated);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(file_name + ":1: key 'model': " + e.what());
  }
}

}  // namespace hybridgait::modelfile_internal

namespace hybridgait::modelfile {

std::unique_ptr<HybridModel> ParseModelFile(std::string_view text, const std::string& file_name) {
  return modelfile_internal::MakeModelOfFile(modelfile_internal::ReadModelEquations(text, file_name),
                                             file_name, nullptr);
}

std::unique_ptr<HybridModel> LoadModelFile(const std::string& path) {
  return ParseModelFile(modelfile_internal::ReadModelFileText(path), path);
}

const ModelDrawing* FileModelDrawing(const HybridModel& model) {
  return modelfile_internal::DrawingOfFileModel(model);
}

void RegisterModelFileLoader(ModelRegistry* registry) {
  registry->RegisterLoader(".toml", [](const std::string& path) { return LoadModelFile(path); });
}

}  // namespace hybridgait::modelfile
