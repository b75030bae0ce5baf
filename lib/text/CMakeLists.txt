# text: the text formats every result and input goes through: JSON (nlohmann-json, shortest
# round-trip numbers), CSV, strict NAME=VALUE assignments and schema-checked option values, and
# the output writer (atomic_file.h: per-kind rules for existing paths, all-or-nothing writes).
find_package(nlohmann_json 3.10 REQUIRED)
hybridgait_add_layer(text
  SOURCES src/json.cc src/csv.cc src/assignments.cc src/atomic_file.cc
  PUBLIC_DEPENDS hybridgait::core nlohmann_json::nlohmann_json)
