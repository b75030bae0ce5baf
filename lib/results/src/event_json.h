// An event of a stride's log as JSON, as the cycle and simulation documents both list them.
#pragma once

#include <string>

#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// {"name", "index", "time"}: the name of the model's event ("unknown" for an index outside them).
inline Json EventToJson(const HybridModel& model, const EventRecord& r) {
  Json e;
  e["name"] = r.event >= 0 && r.event < model.ne()
                  ? model.events()[static_cast<size_t>(r.event)].name
                  : std::string("unknown");
  e["index"] = r.event;
  e["time"] = JsonNumber(r.time);
  return e;
}

}  // namespace hybridgait
