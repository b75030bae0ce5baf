// One declaration per job field: the key (the study file's key, the Python keyword; the flag is
// "--" + key with '-' for '_'), the --help text, the default in words, an example value, where
// the field is offered (command line, study file, Python), and a reference to the member of the
// job description it fills. The command line's flags (apps/hybridgait/cli_fields.h), the study
// reader's keys (lib/study) and the Python module's keywords are each one visitor over these
// declarations. Each job's declaration stands beside its struct (jobs.h, curve_job.h,
// bifurcation_job.h, the first branch's of the last three in branch_fields.h; the model inputs'
// and integrator settings' in model_inputs.h; the study's grid jobs' in study/study.h), so that adding
// an option to a job touches three files: the layer's header (its Options field and OptionSpec),
// the job's header (the job field and its line in VisitFields), and jobs.cc (its resolution into
// the layer's options). This header gathers them all; the kinds are in field_kinds.h.
//
//   VisitFields(job, v) calls v once per field, in the order of the command's --help:
//     v(const NumberField&, std::optional<long>& or std::optional<double>&, OptionPlaces&)
//     v(const ChoiceField<E>&, std::optional<E>&)
//     v(const FlagField&, bool&)
//     v(const TextField&, std::string& or std::optional<std::string>&)
//     v(const NamesField&, std::vector<std::string>&)
//     v(const BoundsField&, std::vector<ParameterBounds>&)          (optimize)
//     v(const NearField&, std::optional<CurveNear>& near, const std::string& with)  (curve)
//     v(const GroupField&, ModelInputOptions&)   the model inputs, declared once below
//     v(const GroupField&, IntegratorFlags&)     the integrator settings, declared once below
//   and VisitFields(ModelInputOptions&, v), VisitFields(IntegratorFlags&, v) visit the groups'
//   own fields (a visitor that wants them recurses; the study reader reads them as the job's
//   [set], [init] and [integrator] tables instead):
//     v(const ModelField&, std::string&)   MODEL, the positional model name
//     v(const AssignmentsField&, std::vector<std::string>& texts,
//       std::vector<std::pair<std::string, double>>& values)   --set, --init
// The job may be const (a visitor that reads a description): the members are then const too.
//
// Values are not range-checked by a visitor: a visitor parses the type (a number, an integer, a
// known name) and records where a number was given (OptionPlaces: a study file's FILE:LINE, or
// the text a flag was given with), and ResolveXJob checks every range once, naming that place.
#pragma once

#include "hybridgait/jobs/bifurcation_job.h"  // VisitFields(BifurcationsJob)
#include "hybridgait/jobs/curve_job.h"         // VisitFields(CurveJob)
#include "hybridgait/jobs/field_kinds.h"       // FieldInfo, NumberField, ChoiceField, ...
#include "hybridgait/jobs/jobs.h"  // VisitFields(SimulateJob, FindCycleJob, ContinueJob, OptimizeJob)
#include "hybridgait/jobs/model_inputs.h"  // VisitFields(ModelInputOptions, IntegratorFlags)
#include "hybridgait/jobs/stride_map_job.h"  // VisitFields(StrideMapJob, FloquetJob)

