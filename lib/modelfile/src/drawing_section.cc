// The [drawing] section of a model file: parsed into graph nodes, evaluated into a Figure.
#include "drawing_section.h"

#include <utility>
#include <vector>

namespace hybridgait::modelfile_internal {

using modelfile::Op;

namespace {

// One part of the figure: its kind and the nodes of its two points and size.
struct PartNodes {
  FigurePartKind kind;
  int ax, ay, bx, by, size;
};

// Evaluates the parts' nodes at a state (not a hot path: the buffers are allocated per figure).
class FileDrawing {
 public:
  FileDrawing(const ModelEquations& eq, std::vector<PartNodes> parts, int slope, bool stands,
              std::pair<int, int> stand, std::pair<int, int> focus)
      : parts_(std::move(parts)), slope_(slope), stands_(stands), stand_(stand), focus_(focus),
        ny_(eq.y.size()), nz_(eq.z.size()), np_(eq.p.size()), inputs_(eq.num_inputs()),
        buffer_(eq.graph.size()) {
    std::vector<int> out{slope_, stand_.first, stand_.second, focus_.first, focus_.second};
    for (const PartNodes& p : parts_) out.insert(out.end(), {p.ax, p.ay, p.bx, p.by, p.size});
    program_ = Program(eq.graph, out);
  }

  Figure Draw(const double* y, const double* z, const double* p) const {
    std::vector<double> in(static_cast<size_t>(inputs_), 0.0), v(static_cast<size_t>(buffer_));
    size_t k = 1;  // input 0 is the time
    for (int i = 0; i < ny_; ++i) in[k++] = y[i];
    for (int i = 0; i < nz_; ++i) in[k++] = z[i];
    for (int i = 0; i < np_; ++i) in[k++] = p[i];
    program_.Run(in.data(), v.data());
    const auto at = [&](int node) { return v[static_cast<size_t>(node)]; };
    Figure f;
    f.slope = at(slope_);
    for (const PartNodes& part : parts_) {
      f.Add(part.kind, {at(part.ax), at(part.ay)}, {at(part.bx), at(part.by)}, at(part.size));
    }
    const Eigen::Vector2d focus(at(focus_.first), at(focus_.second));
    if (stands_) {
      f.Stand({at(stand_.first), at(stand_.second)}, focus);
    } else {
      f.focus = focus;
    }
    return f;
  }

 private:
  std::vector<PartNodes> parts_;
  int slope_;
  bool stands_;
  std::pair<int, int> stand_, focus_;
  int ny_, nz_, np_, inputs_, buffer_;
  Program program_;
};

}  // namespace

std::shared_ptr<const ModelDrawing> ReadDrawing(const toml::table& root, const std::string& file,
                                                ModelEquations* eq, const DrawingSources& sources,
                                                const ReaderHooks& hooks) {
  const toml::node* section = root.get("drawing");
  if (section == nullptr) return nullptr;
  const toml::table* t = section->as_table();
  if (t == nullptr) FailAt(file, section, "drawing", "must be a table; write it as [drawing]");
  hooks.check_keys(*t, "drawing", {"slope", "stand", "focus", "size", "links", "feet", "bodies", "springs"});
  Graph& G = eq->graph;
  const auto expr_or = [&](const toml::table& table, const std::string& path, const char* key, int fallback) {
    const toml::node* n = table.get(key);
    return n == nullptr ? fallback : hooks.expr(*n, path + "." + key);
  };
  const int size = expr_or(*t, "drawing", "size", G.Constant(0.05));
  const auto point = [&](const toml::node& n, const std::string& key) {
    const std::string name = hooks.string(n, key, "hip");
    int x = -1, y = -1;
    if (!sources.point(name, &x, &y)) {
      FailAt(file, &n, key, "there is nothing named '" + name + "' to draw; known points, contacts, bodies and links: " +
                                sources.known_points + "; fix the spelling");
    }
    return std::make_pair(x, y);
  };
  const auto list = [&](const char* key, const std::string& how) {
    std::vector<const toml::node*> items;
    const toml::node* n = t->get(key);
    if (n == nullptr) return items;
    const toml::array* a = n->as_array();
    if (a == nullptr) FailAt(file, n, std::string("drawing.") + key, "must be an array; write e.g. " + how);
    for (const toml::node& item : *a) items.push_back(&item);
    return items;
  };
  std::vector<PartNodes> parts;
  // Links: pairs of points.
  const auto links = list("links", "links = [[\"foot\", \"hip\"]]");
  for (size_t i = 0; i < links.size(); ++i) {
    const std::string key = "drawing.links[" + std::to_string(i) + "]";
    const auto [na, nb] = hooks.pair(*links[i], key);
    const auto a = point(*na, key + "[0]"), b = point(*nb, key + "[1]");
    parts.push_back({FigurePartKind::kLink, a.first, a.second, b.first, b.second, G.Constant(0)});
  }
  // Feet: contacts (their radius, and the sole point that turns with their angle) or points.
  const auto feet = list("feet", "feet = [\"stance_foot\"]");
  for (size_t i = 0; i < feet.size(); ++i) {
    const std::string key = "drawing.feet[" + std::to_string(i) + "]";
    const std::string name = hooks.string(*feet[i], key, "stance_foot");
    int x = -1, y = -1, angle = -1, radius = -1;
    if (sources.contact(name, &x, &y, &angle, &radius)) {
      // The sole point: the rim point below the centre at angle 0, turned with the foot.
      const int sx = G.Add(x, G.Mul(radius, G.Make(Op::kSin, angle)));
      const int sy = G.Sub(y, G.Mul(radius, G.Make(Op::kCos, angle)));
      parts.push_back({FigurePartKind::kFoot, x, y, sx, sy, radius});
    } else {
      const auto c = point(*feet[i], key);
      parts.push_back({FigurePartKind::kFoot, c.first, c.second, c.first, c.second, G.Constant(0)});
    }
  }
  // Bodies: a name, or { name, size }.
  std::pair<int, int> first_body{-1, -1};
  const auto bodies = list("bodies", "bodies = [\"hip\", { name = \"trunk\", size = \"0.1\" }]");
  for (size_t i = 0; i < bodies.size(); ++i) {
    const std::string key = "drawing.bodies[" + std::to_string(i) + "]";
    const toml::node* name = bodies[i];
    int body_size = size;
    if (const toml::table* bt = bodies[i]->as_table()) {
      hooks.check_keys(*bt, key, {"name", "size"});
      name = bt->get("name");
      if (name == nullptr) FailAt(file, bodies[i], key + ".name", "missing; write { name = \"hip\", size = \"0.1\" }");
      body_size = expr_or(*bt, key, "size", size);
    }
    const auto c = point(*name, bodies[i]->is_table() ? key + ".name" : key);
    if (first_body.first < 0) first_body = c;
    parts.push_back({FigurePartKind::kBody, c.first, c.second, c.first, c.second, body_size});
  }
  // Springs: a name of [[springs]], or a pair of points.
  const auto springs = list("springs", "springs = [\"leg\"] or [[\"foot\", \"hip\"]]");
  for (size_t i = 0; i < springs.size(); ++i) {
    const std::string key = "drawing.springs[" + std::to_string(i) + "]";
    int ax = -1, ay = -1, bx = -1, by = -1;
    if (springs[i]->is_array()) {
      const auto [na, nb] = hooks.pair(*springs[i], key);
      const auto a = point(*na, key + "[0]"), b = point(*nb, key + "[1]");
      ax = a.first, ay = a.second, bx = b.first, by = b.second;
    } else {
      const std::string name = hooks.string(*springs[i], key, "leg");
      if (!sources.spring(name, &ax, &ay, &bx, &by)) {
        FailAt(file, springs[i], key, "there is no spring '" + name + "'; name a [[springs]] entry or give two points, [\"foot\", \"hip\"]");
      }
    }
    parts.push_back({FigurePartKind::kSpring, ax, ay, bx, by, size});
  }
  if (parts.empty()) {
    FailAt(file, section, "drawing", "draws nothing; list links, bodies, feet or springs (or remove the section)");
  }
  const int slope = expr_or(*t, "drawing", "slope", G.Constant(0));
  const toml::node* stand = t->get("stand");
  const std::pair<int, int> stand_at = stand != nullptr ? point(*stand, "drawing.stand")
                                                        : std::make_pair(G.Constant(0), G.Constant(0));
  std::pair<int, int> focus = stand_at;
  if (const toml::node* f = t->get("focus")) {
    focus = point(*f, "drawing.focus");
  } else if (first_body.first >= 0) {
    focus = first_body;
  }
  const auto drawing = std::make_shared<const FileDrawing>(*eq, std::move(parts), slope, stand != nullptr, stand_at, focus);
  auto out = std::make_shared<ModelDrawing>();
  out->draw = [drawing](const double* y, const double* z, const double* p) { return drawing->Draw(y, z, p); };
  return out;
}

}  // namespace hybridgait::modelfile_internal
