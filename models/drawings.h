// The pictures of the built-in models (hybridgait/core/drawing.h), by model name.
//
// To give a new model its picture: write models/<name>/<name>_drawing.cc defining
//   ModelDrawing <Name>Drawing();   // returns {&Draw<Name>, frame_shift or nullptr}
// with a function Figure Draw<Name>(const double* y, const double* z, const double* p) that places
// its links, feet, main body, springs and actuators (FigurePart) in the model's drawing frame,
// then add that file to models/CMakeLists.txt and one line to the table in models/drawings.cc.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/core/drawing.h"

namespace hybridgait {

// The drawing of built-in model `model`; nullptr if it has none.
const ModelDrawing* FindDrawing(const std::string& model);

// Names of the models that have a drawing, sorted.
std::vector<std::string> DrawnModels();

}  // namespace hybridgait
