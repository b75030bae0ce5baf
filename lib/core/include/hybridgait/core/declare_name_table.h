// HYBRIDGAIT_NAME_TABLE(Enum, table, what, names): beside an enum, in its namespace, declares its
// name table `table` (NameTable<Enum>{what, names}, hybridgait/core/name_table.h) and
// `const char* ToString(Enum)`, the table's name of a value, so that every enum's ToString is the
// same lookup in its one table. Used with a trailing semicolon:
//
//   inline constexpr NamedValue<IntegratorMethod> kIntegratorMethodNames[] = {...};
//   HYBRIDGAIT_NAME_TABLE(IntegratorMethod, kIntegratorMethods, "integrator",
//                         kIntegratorMethodNames);
#pragma once

#include "hybridgait/core/name_table.h"

#define HYBRIDGAIT_NAME_TABLE(Enum, table, what, names)               \
  inline constexpr ::hybridgait::NameTable<Enum> table{what, names};  \
  inline const char* ToString(Enum value) { return table.Name(value); } \
  static_assert(true, "HYBRIDGAIT_NAME_TABLE is used with a trailing semicolon")
