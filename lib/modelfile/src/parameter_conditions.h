// Internal to the modelfile layer: [[conditions]], conditions that couple parameters (the passive
// biped's rFoot <= l_0), written as expressions of the parameters. The model checks them with the
// parameters' own bounds (HybridModel::CheckParameters) wherever parameters are set.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "file_model.h"
#include "reader_hooks.h"

namespace hybridgait::modelfile_internal {

// Reads root's [[conditions]] into eq->conditions (nodes of eq's graph). Throws the reader's
// one-line InvalidArgument on a bad entry, or if the defaults break a condition.
void ReadConditions(const toml::table& root, const std::string& file, ModelEquations* eq,
                    const ReaderHooks& hooks);

// Throws InvalidArgument naming the first condition of eq that p breaks: its name, its text, the
// values of the parameters it uses and its fix.
void CheckConditions(const ModelEquations& eq, const Program& program, const double* p);

}  // namespace hybridgait::modelfile_internal
