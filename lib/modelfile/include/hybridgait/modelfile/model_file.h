// Model files: a planar legged system described in TOML and loaded at run time.
//
// The file gives coordinates with their rates, parameters, discrete states, bodies (mass, inertia,
// centre position and angle as expressions of the coordinates and parameters), generalized forces,
// springs and a potential, contacts (point or rolling feet), events with their guards and jump maps
// (plastic impacts with complementarity, assignments as expressions), the Poincare section and
// the stride outputs. The reader derives the mass matrix, the Coriolis, centrifugal and gravity
// terms and the contact Jacobians symbolically (expression.h) and returns an ordinary
// HybridModel: every analysis, the Jet Jacobians included, works with it. The format is described
// in docs/model_authors_guide.md ("Model files").
//
// Every error of a file is an InvalidArgument of one line "FILE:LINE: key 'x': problem; fix".
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "hybridgait/core/drawing.h"
#include "hybridgait/core/model.h"
#include "hybridgait/core/registry.h"

namespace hybridgait::modelfile {

// The model of the file at `path`. Throws InvalidArgument (see above).
std::unique_ptr<HybridModel> LoadModelFile(const std::string& path);

// The model of `text`, named `file_name` in messages.
std::unique_ptr<HybridModel> ParseModelFile(std::string_view text, const std::string& file_name);

// The drawing of a model read from a file with a [drawing] section (what `animate` and the study
// report draw); nullptr for any other model. Valid as long as the model is.
const ModelDrawing* FileModelDrawing(const HybridModel& model);

// Registers LoadModelFile as the registry's loader of names ending in ".toml".
void RegisterModelFileLoader(ModelRegistry* registry);

}  // namespace hybridgait::modelfile
