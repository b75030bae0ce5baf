// Internal to the modelfile layer: the joint tree of a model file ([[joints]]), an alternative to
// writing body positions as expressions.
//
// Each joint creates one link (a planar frame: origin and angle) hanging from a parent link or from
// `ground`: a revolute joint turns the link by a coordinate, a prismatic joint slides it along an
// axis of the parent, a floating joint (a planar floating base) gives it two translations and a
// rotation. Bodies, points and contacts are then placed in a link's frame (`link`, `at`); the
// reader derives everything else from the resulting positions exactly as from expressions.
//
// The structure (parents, cycles, coordinates) is checked when the file is read; a link's frame is
// built in the expression graph on first use, its parent's first.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "file_model.h"
#include "reader_hooks.h"

namespace hybridgait::modelfile_internal {

class JointTree {
 public:
  struct Frame {
    int x = -1, y = -1, angle = -1;  // graph nodes of the origin and the angle (from the ground's x axis)
  };

  // Reads root's [[joints]] (none: an empty tree) and checks its structure. `eq` gives the
  // coordinates; `graph` receives the frames.
  void Read(const toml::table& root, const std::string& file, const ModelEquations& eq, Graph* graph,
            ReaderHooks hooks);

  bool empty() const { return links_.empty(); }
  // The links in file order.
  std::vector<std::string> LinkNames() const;

  // The frame of `link` (built on first use, its parent's first).
  Frame FrameOf(const std::string& link);
  // The world position of the point `at` (a pair of expressions in the link's frame; nullptr: the
  // origin) of the link named by `link_node`: its x and y nodes, and the link's angle node.
  struct Placed {
    int x = -1, y = -1, angle = -1;
  };
  Placed Place(const toml::node& link_node, const toml::node* at, const std::string& path);

 private:
  enum class Kind { kRevolute, kPrismatic, kFloating };
  struct Link {
    std::string name, parent;  // parent: a link or "ground"
    Kind kind = Kind::kRevolute;
    std::vector<int> coordinates;  // indices into the coordinates (1, or 3 for floating: x, y, angle)
    const toml::table* table = nullptr;
    std::string path;
    bool absolute = false;  // revolute: the angle is measured from the ground, not from the parent
    double sign = 1;        // revolute and prismatic: +1 or -1 times the coordinate
    int state = 0;          // 0: not built, 1: being built (a cycle if met again), 2: built
    Frame frame;
  };
  const Link& Find(const toml::node& link_node, const std::string& key) const;
  std::string KnownLinks() const;

  std::string file_;
  const ModelEquations* eq_ = nullptr;
  Graph* g_ = nullptr;
  ReaderHooks hooks_;
  std::vector<Link> links_;
  std::map<std::string, size_t> index_;
};

}  // namespace hybridgait::modelfile_internal
