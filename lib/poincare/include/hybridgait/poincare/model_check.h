// The model contract as a library: the checks every hybrid model must pass (declared layouts,
// finite defaults, exact derivatives against central differences, jump maps that land on the
// Poincare section, stride-ending events armed correctly, one stride from the default state with
// finite outputs), each reported by name with what failed and how to fix it.
//
// `hybridgait check-model MODEL` runs them on a built-in model, a model file or a plugin's model
// (a plugin author's contract suite, hybridgait_add_model_test in the SDK); tests/models runs them
// over every registered model. Not a hot path: the checks allocate freely.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/core/model.h"
#include "hybridgait/core/name_table.h"

namespace hybridgait {

enum class ModelCheckStatus { kPassed, kFailed, kSkipped };
inline constexpr NamedValue<ModelCheckStatus> kModelCheckStatusNames[] = {
    {ModelCheckStatus::kPassed, "passed"},
    {ModelCheckStatus::kFailed, "failed"},
    {ModelCheckStatus::kSkipped, "skipped"},
};
inline constexpr NameTable<ModelCheckStatus> kModelCheckStatuses{"model check status",
                                                                 kModelCheckStatusNames};

struct ModelCheckResult {
  std::string name;   // "flow_jacobian", ... (ModelCheckNames())
  std::string title;  // what is checked, one line
  ModelCheckStatus status = ModelCheckStatus::kPassed;
  // kFailed: the first failure found, with the values involved, and how many failures in all;
  // kSkipped: why the check does not apply to this model. Empty when passed.
  std::string message;
  std::string fix;  // kFailed: what to change in the model
  bool failed() const { return status == ModelCheckStatus::kFailed; }
};

struct ModelCheckOptions {
  // Simulate one stride from the default state (the one_stride check); false skips it.
  bool simulate = true;
};

// The checks in the order CheckModel runs them.
const std::vector<std::string>& ModelCheckNames();

// Runs every check on `model` at its default state, parameters and a few seeded perturbations of
// the state (the same on every run). Never throws for a faulty model: an exception thrown by the
// model is a failure of the check that called it.
std::vector<ModelCheckResult> CheckModel(const HybridModel& model,
                                         const ModelCheckOptions& options = {});

}  // namespace hybridgait
