// A model file compiled into a plugin: the file's expression graph emitted as straight-line C++ by
// hybridgait-emit-cpp (apps/emit_cpp) and built by the SDK's hybridgait_add_model(TARGET
// FILE.toml) (docs/model_authors_guide.md, "A model file as a plugin").
//
// The generated source holds the file's text and one compiled function per program of the file
// model (the flow map's mass matrix, forces and rates; the guards; the impacts' matrices; the jump
// maps; the section's dependent coordinates; ...), for double and for the Jet type the model's
// exact Jacobians use. At registration the plugin reads its text as the file loader does (same
// layouts, events, section, outputs, drawing, checks) and runs the compiled functions where the
// file model would interpret the graph: the same operations in the same order, so the same values.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <ceres/jet.h>

#include "hybridgait/core/model.h"
#include "hybridgait/core/plugin.h"

namespace hybridgait::modelfile {

// One program of the file model compiled: writes the program's output nodes into v (indexed by
// node id) from the graph's inputs `in`. Null where that scalar type is not generated.
struct GeneratedProgram {
  void (*run)(const double* in, double* v) = nullptr;
  void (*run_jet4)(const ceres::Jet<double, 4>* in, ceres::Jet<double, 4>* v) = nullptr;
  void (*run_jet8)(const ceres::Jet<double, 8>* in, ceres::Jet<double, 8>* v) = nullptr;
  void (*run_jet16)(const ceres::Jet<double, 16>* in, ceres::Jet<double, 16>* v) = nullptr;
  void (*run_jet32)(const ceres::Jet<double, 32>* in, ceres::Jet<double, 32>* v) = nullptr;
  // The flow program's entry only, for a file without contacts held by the discrete state: the
  // whole double flow map (HybridModel::FlowMap), the program and the mass-matrix solve M ddq = h
  // in one function, the Cholesky factorization unrolled for the file's size with the structural
  // zeros of M and of its factor dropped (the file model's operations otherwise, in its order).
  void (*flow)(double t, const double* y, const double* z, const double* p, double* dydt) = nullptr;
};

// What a generated source defines: the file and the graph its programs were generated from.
struct GeneratedModelFile {
  const char* file_name;        // the .toml's name, for messages
  const char* text;             // its text
  int graph_size;               // the expression graph's node count ...
  std::uint64_t fingerprint;    // ... and Fingerprint (expression.h)
  int num_programs;
  const GeneratedProgram* programs;
};

// The model of `file` running its compiled programs. Throws InvalidArgument if the text does not
// read (FILE:LINE as the loader) or reads into another graph than the one generated (a generator
// of another hybridgait version: regenerate).
std::unique_ptr<HybridModel> MakeGeneratedModel(const GeneratedModelFile& file);

// Registers the model of `file` under its [model] name, with its drawing.
void RegisterGeneratedModel(PluginRegistrar& registrar, const GeneratedModelFile& file);

// The C++ source of a plugin of the model file at `path` (what hybridgait-emit-cpp writes): the
// programs, the file's text, and the entry point HYBRIDGAIT_PLUGIN(plugin_name, ...). Throws
// InvalidArgument for a file the loader refuses.
std::string EmitModelFilePlugin(const std::string& path, const std::string& plugin_name);

}  // namespace hybridgait::modelfile
