// Internal to the modelfile layer: the [drawing] section of a model file, which says what of the
// model `animate` and the study report draw: links between points, feet, bodies and springs, the
// point the figure stands on and the one the camera follows. The reader gives the names the
// section may use (points, contacts, bodies, links, springs) as graph nodes; the drawing evaluates
// them from the state with a program of its own.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <toml++/toml.h>

#include "file_model.h"
#include "hybridgait/core/drawing.h"
#include "reader_hooks.h"

namespace hybridgait::modelfile_internal {

// Where the names of a drawing lie, as graph nodes; each returns false for a name it does not know.
struct DrawingSources {
  // A point's centre: a point of [points], a contact (its centre), a body (its centre) or a link
  // (its origin).
  std::function<bool(const std::string& name, int* x, int* y)> point;
  // A contact's centre, angle and radius.
  std::function<bool(const std::string& name, int* x, int* y, int* angle, int* radius)> contact;
  // A spring's two ends.
  std::function<bool(const std::string& name, int* ax, int* ay, int* bx, int* by)> spring;
  std::string known_points;  // for messages: the names `point` knows
};

// The drawing of root's [drawing] table over eq's graph (nodes are added to it), or null if the
// file has none. Throws the reader's one-line InvalidArgument on a bad section.
std::shared_ptr<const ModelDrawing> ReadDrawing(const toml::table& root, const std::string& file,
                                                ModelEquations* eq, const DrawingSources& sources,
                                                const ReaderHooks& hooks);

}  // namespace hybridgait::modelfile_internal
