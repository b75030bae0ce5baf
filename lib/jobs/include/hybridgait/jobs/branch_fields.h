// The fields of a first branch, declared once for the three jobs that follow one: continue
// (jobs.h), bifurcations (its job.branch, bifurcation_job.h) and curve (curve_job.h). Each job's
// VisitFields calls VisitBranchFields with its own texts and defaults (BranchTexts) and its own
// fields between the branch's end and its steps (continue's from, the tree's limits, the curve's
// second parameter), so that the branch's keys, types and specs are written in one place.
#pragma once

#include <string>

#include "hybridgait/continuation/continuation.h"  // option::kTo, kStep, kMaxStep, kMaxPoints
#include "hybridgait/jobs/field_kinds.h"

namespace hybridgait::field {

// What differs between the first branches of the jobs.
struct BranchTexts {
  const char* param_help = "";      // "Continued parameter (e.g. slope)"
  const char* param_example = "";   // "slope"
  const char* param_required = "";  // a study job without param is refused with this
  const char* to_required = "";     // ... without to
  std::string step_default, max_step_default, max_points_default;
  std::string max_points_note;  // empty: "default " + max_points_default
};

// v over param and to, then between() (the job's fields there, in --help order), then step,
// max_step and max_points; every number's place in `places`. The members may be const (a
// visitor that reads a description).
template <typename V, typename Text, typename Real, typename Count, typename Places,
          typename Between>
void VisitBranchFields(V&& v, const BranchTexts& t, Text& param, Real& to, Real& step,
                       Real& max_step, Count& max_points, Places& places, Between&& between) {
  v(TextField{Required(Info("param", t.param_help, "", "NAME", t.param_example),
                       t.param_required)},
    param);
  NumberField end = Num(option::kTo, "", "required", "VALUE");
  end.info.required = t.to_required;
  v(end, to, places);
  between();
  v(Num(option::kStep, t.step_default, "H"), step, places);
  v(Num(option::kMaxStep, t.max_step_default, "H"), max_step, places);
  v(Num(option::kMaxPoints, t.max_points_default,
        t.max_points_note.empty() ? "default " + t.max_points_default : t.max_points_note, "N"),
    max_points, places);
}

}  // namespace hybridgait::field
