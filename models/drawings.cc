#include "drawings.h"

#include <algorithm>
#include <map>

namespace hybridgait {

// Defined in models/<name>/<name>_drawing.cc.
ModelDrawing ActuatedBipedDrawing();
ModelDrawing BouncingBallDrawing();
ModelDrawing BoundingQuadrupedDrawing();
ModelDrawing CompassGaitDrawing();
ModelDrawing PassiveBipedDrawing();
ModelDrawing RimlessWheelDrawing();
ModelDrawing SimplestWalkerDrawing();

namespace {

const std::map<std::string, ModelDrawing>& Table() {
  static const std::map<std::string, ModelDrawing> table{
      {"actuated_biped", ActuatedBipedDrawing()},
      {"bouncing_ball", BouncingBallDrawing()},
      {"bounding_quadruped", BoundingQuadrupedDrawing()},
      {"compass_gait", CompassGaitDrawing()},
      {"passive_biped", PassiveBipedDrawing()},
      {"rimless_wheel", RimlessWheelDrawing()},
      {"simplest_walker", SimplestWalkerDrawing()},
  };
  return table;
}

}  // namespace

const ModelDrawing* FindDrawing(const std::string& model) {
  const auto found = Table().find(model);
  return found == Table().end() ? nullptr : &found->second;
}

std::vector<std::string> DrawnModels() {
  std::vector<std::string> names;
  for (const auto& entry : Table()) names.push_back(entry.first);
  return names;
}

}  // namespace hybridgait
