// The joint tree of a model file: structure checks and the link frames in the expression graph.
#include "joint_tree.h"

#include <set>

#include "hybridgait/core/errors.h"

namespace hybridgait::modelfile_internal {

using modelfile::Op;

void FailAt(const std::string& file, const toml::node* node, const std::string& key,
            const std::string& what) {
  int line = 1;
  if (node != nullptr && node->source().begin.line > 0) line = static_cast<int>(node->source().begin.line);
  std::string message = file + ":" + std::to_string(line) + ": key '" + key + "': " + what;
  for (char& ch : message) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
  }
  throw InvalidArgument(message);
}

namespace {

constexpr const char* kGround = "ground";

}  // namespace

void JointTree::Read(const toml::table& root, const std::string& file, const ModelEquations& eq,
                     Graph* graph, ReaderHooks hooks) {
  file_ = file;
  eq_ = &eq;
  g_ = graph;
  hooks_ = std::move(hooks);
  const auto tables = hooks_.tables(root, "joints");
  // Which joint drives each coordinate (each coordinate drives at most one joint).
  std::map<int, std::string> driven;
  const auto coordinate = [&](const toml::node& n, const std::string& key, const std::string& link) {
    const std::string c = hooks_.string(n, key, "theta");
    for (int i = 0; i < eq.nq; ++i) {
      if (eq.y[eq.q_state[static_cast<size_t>(i)]].name != c) continue;
      const auto [it, fresh] = driven.emplace(i, link);
      if (!fresh) {
        FailAt(file_, &n, key, "the coordinate '" + c + "' already drives joint '" + it->second +
                                   "'; give each joint its own coordinate");
      }
      return i;
    }
    std::vector<std::string> names;
    for (int i = 0; i < eq.nq; ++i) names.push_back(eq.y[eq.q_state[static_cast<size_t>(i)]].name);
    FailAt(file_, &n, key, "there is no coordinate '" + c + "'; known coordinates: " + JoinNames(names) +
                               "; declare it as a [[coordinates]] entry or fix its spelling");
  };
  for (size_t j = 0; j < tables.size(); ++j) {
    const toml::table& t = *tables[j];
    Link l;
    l.path = "joints[" + std::to_string(j) + "]";
    l.table = &t;
    hooks_.check_keys(t, l.path, {"name", "parent", "type", "coordinate", "coordinates", "at", "angle",
                                  "axis", "sign", "measured", "description"});
    const toml::node* name = t.get("name");
    if (name == nullptr) FailAt(file_, &t, l.path + ".name", "missing; name the link this joint moves, e.g. name = \"thigh\"");
    l.name = hooks_.name(*name, l.path + ".name");
    if (l.name == kGround) FailAt(file_, name, l.path + ".name", "'ground' is the fixed world frame; give the link another name");
    if (index_.count(l.name)) {
      FailAt(file_, name, l.path + ".name", "link '" + l.name + "' is moved by two joints; give each joint its own link name");
    }
    hooks_.declare(l.name, name, l.path + ".name");
    const toml::node* parent = t.get("parent");
    if (parent == nullptr) {
      FailAt(file_, &t, l.path + ".parent", "missing; name the link it hangs from, or parent = \"ground\"");
    }
    l.parent = hooks_.string(*parent, l.path + ".parent", kGround);
    const toml::node* type = t.get("type");
    if (type == nullptr) {
      FailAt(file_, &t, l.path + ".type", "missing; write type = \"revolute\", \"prismatic\" or \"floating\"");
    }
    const std::string kind = hooks_.string(*type, l.path + ".type", "revolute");
    if (kind == "revolute") {
      l.kind = Kind::kRevolute;
    } else if (kind == "prismatic") {
      l.kind = Kind::kPrismatic;
    } else if (kind == "floating") {
      l.kind = Kind::kFloating;
    } else {
      FailAt(file_, type, l.path + ".type", "unknown joint type '" + kind + "'; use \"revolute\", \"prismatic\" or \"floating\"");
    }
    const toml::node* one = t.get("coordinate");
    const toml::node* three = t.get("coordinates");
    if (l.kind == Kind::kFloating) {
      if (one != nullptr || three == nullptr) {
        FailAt(file_, one != nullptr ? one : &t, l.path + ".coordinates",
               "a floating joint takes three coordinates; write coordinates = [\"x\", \"y\", \"angle\"]");
      }
      const toml::array* a = three->as_array();
      if (a == nullptr || a->size() != 3) {
        FailAt(file_, three, l.path + ".coordinates", "must list three coordinates (x, y, angle); write coordinates = [\"x\", \"y\", \"angle\"]");
      }
      for (size_t k = 0; k < 3; ++k) l.coordinates.push_back(coordinate((*a)[k], l.path + ".coordinates[" + std::to_string(k) + "]", l.name));
      if (l.parent != kGround) {
        FailAt(file_, parent, l.path + ".parent", "a floating joint (a planar floating base) hangs from the ground; write parent = \"ground\"");
      }
      for (const char* key : {"sign", "measured", "axis"}) {
        if (t.get(key)) FailAt(file_, t.get(key), l.path + "." + key, "does not apply to a floating joint; remove it");
      }
    } else {
      if (three != nullptr || one == nullptr) {
        FailAt(file_, three != nullptr ? three : &t, l.path + ".coordinate",
               "a " + kind + " joint takes one coordinate; write coordinate = \"NAME\"");
      }
      l.coordinates.push_back(coordinate(*one, l.path + ".coordinate", l.name));
    }
    if (const toml::node* s = t.get("sign")) {
      const auto* i = s->as_integer();
      if (i == nullptr || (i->get() != 1 && i->get() != -1)) {
        FailAt(file_, s, l.path + ".sign", "must be 1 or -1 (the coordinate's sense); write sign = -1");
      }
      l.sign = static_cast<double>(i->get());
    }
    if (const toml::node* m = t.get("measured")) {
      const std::string how = hooks_.string(*m, l.path + ".measured", "relative");
      if (l.kind != Kind::kRevolute) FailAt(file_, m, l.path + ".measured", "applies to revolute joints only; remove it");
      if (how != "relative" && how != "absolute") {
        FailAt(file_, m, l.path + ".measured", "unknown '" + how + "'; use \"relative\" (from the parent link) or \"absolute\" (from the ground)");
      }
      l.absolute = how == "absolute";
    }
    if (t.get("axis") && l.kind != Kind::kPrismatic) {
      FailAt(file_, t.get("axis"), l.path + ".axis", "applies to prismatic joints only; remove it");
    }
    if (const toml::node* d = t.get("description")) hooks_.string(*d, l.path + ".description", "hip joint");
    index_[l.name] = links_.size();
    links_.push_back(std::move(l));
  }
  // Every parent exists, and following parents reaches the ground.
  for (const Link& l : links_) {
    if (l.parent != kGround && !index_.count(l.parent)) {
      FailAt(file_, l.table->get("parent"), l.path + ".parent",
             "there is no link '" + l.parent + "'; known links: " + KnownLinks() +
                 "; declare its [[joints]] entry or fix the spelling");
    }
  }
  for (const Link& l : links_) {
    std::vector<std::string> chain{l.name};
    std::string at = l.parent;
    while (at != kGround) {
      chain.push_back(at);
      if (at == l.name) {
        FailAt(file_, l.table->get("parent"), l.path + ".parent",
               "the joint tree has a cycle (" + JoinNames(chain, " -> ") +
                   "); hang one of these links from the ground or from a link outside the cycle");
      }
      if (chain.size() > links_.size() + 1) break;  // a cycle further up: reported at its own link
      at = links_[index_.at(at)].parent;
    }
  }
}

std::vector<std::string> JointTree::LinkNames() const {
  std::vector<std::string> names;
  for (const Link& l : links_) names.push_back(l.name);
  return names;
}

std::string JointTree::KnownLinks() const {
  std::vector<std::string> names{kGround};
  for (const Link& l : links_) names.push_back(l.name);
  return JoinNames(names);
}

const JointTree::Link& JointTree::Find(const toml::node& link_node, const std::string& key) const {
  const std::string name = hooks_.string(link_node, key, "thigh");
  const auto it = index_.find(name);
  if (it == index_.end()) {
    FailAt(file_, &link_node, key,
           "there is no link '" + name + "' in the joint tree, so what is placed here hangs from nothing; "
           "known links: " + (links_.empty() ? std::string("none (the file has no [[joints]])") : KnownLinks()) +
               "; declare a [[joints]] entry that moves it or fix the spelling");
  }
  return links_[it->second];
}

JointTree::Frame JointTree::FrameOf(const std::string& link) {
  Graph& G = *g_;
  if (link == kGround) return {G.Constant(0), G.Constant(0), G.Constant(0)};
  Link& l = links_[index_.at(link)];
  if (l.state == 2) return l.frame;
  if (l.state == 1) {
    FailAt(file_, l.table, l.path, "the frame of link '" + link + "' depends on itself (through its joint's "
                              "expressions); write the joint's at, angle and axis without this link");
  }
  l.state = 1;
  const Frame p = FrameOf(l.parent);
  const toml::table& t = *l.table;
  const auto expr_or = [&](const char* k, double fallback) {
    const toml::node* n = t.get(k);
    return n == nullptr ? G.Constant(fallback) : hooks_.expr(*n, l.path + "." + k);
  };
  int ax = G.Constant(0), ay = G.Constant(0);
  if (const toml::node* at = t.get("at")) {
    const auto [nx, ny] = hooks_.pair(*at, l.path + ".at");
    ax = hooks_.expr(*nx, l.path + ".at[0]");
    ay = hooks_.expr(*ny, l.path + ".at[1]");
  }
  const int offset = expr_or("angle", 0);
  const auto q = [&](size_t k) { return G.Input(eq_->InputOfY(eq_->q_state[static_cast<size_t>(l.coordinates[k])])); };
  int angle = -1;
  switch (l.kind) {
    case Kind::kRevolute:
      angle = G.Add(G.Add(l.absolute ? G.Constant(0) : p.angle, offset), G.Mul(G.Constant(l.sign), q(0)));
      break;
    case Kind::kPrismatic: {
      const int axis = expr_or("axis", 0);
      const int s = G.Mul(G.Constant(l.sign), q(0));
      ax = G.Add(ax, G.Mul(s, G.Make(Op::kCos, axis)));
      ay = G.Add(ay, G.Mul(s, G.Make(Op::kSin, axis)));
      angle = G.Add(p.angle, offset);
      break;
    }
    case Kind::kFloating:
      ax = G.Add(ax, q(0));
      ay = G.Add(ay, q(1));
      angle = G.Add(G.Add(p.angle, offset), q(2));
      break;
  }
  const int c = G.Make(Op::kCos, p.angle), s = G.Make(Op::kSin, p.angle);
  l.frame.x = G.Add(p.x, G.Sub(G.Mul(c, ax), G.Mul(s, ay)));
  l.frame.y = G.Add(p.y, G.Add(G.Mul(s, ax), G.Mul(c, ay)));
  l.frame.angle = angle;
  l.state = 2;
  return l.frame;
}

JointTree::Placed JointTree::Place(const toml::node& link_node, const toml::node* at, const std::string& path) {
  Graph& G = *g_;
  const Link& l = Find(link_node, path + ".link");
  const Frame f = FrameOf(l.name);
  if (at == nullptr) return {f.x, f.y, f.angle};
  const auto [nx, ny] = hooks_.pair(*at, path + ".at");
  const int ax = hooks_.expr(*nx, path + ".at[0]"), ay = hooks_.expr(*ny, path + ".at[1]");
  const int c = G.Make(Op::kCos, f.angle), s = G.Make(Op::kSin, f.angle);
  return {G.Add(f.x, G.Sub(G.Mul(c, ax), G.Mul(s, ay))), G.Add(f.y, G.Add(G.Mul(s, ax), G.Mul(c, ay))), f.angle};
}

}  // namespace hybridgait::modelfile_internal
