// Names of the multibody layer's status values (for messages and JSON), from their name tables.
#include "hybridgait/multibody/multibody.h"

namespace hybridgait::multibody {

const char* ToString(SolveStatus s) { return kSolveStatuses.Name(s); }
const char* ToString(ImpactStatus s) { return kImpactStatuses.Name(s); }

}  // namespace hybridgait::multibody
