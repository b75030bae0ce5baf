// Names of the multibody layer's status values (for messages and JSON).
#include "hybridgait/multibody/multibody.h"

namespace hybridgait::multibody {

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOk: return "ok";
    case SolveStatus::kSingular: return "singular";
    case SolveStatus::kInvalidContactSet: return "invalid_contact_set";
  }
  return "unknown";
}

const char* ToString(ImpactStatus s) {
  switch (s) {
    case ImpactStatus::kOk: return "ok";
    case ImpactStatus::kSingular: return "singular";
    case ImpactStatus::kNoConsistentSet: return "no_consistent_set";
    case ImpactStatus::kInvalidContactSet: return "invalid_contact_set";
  }
  return "unknown";
}

}  // namespace hybridgait::multibody
