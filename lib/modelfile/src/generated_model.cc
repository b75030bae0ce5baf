// Model files as plugins: the C++ source that hybridgait-emit-cpp writes from a file, and the
// registration of the model that source compiles to (generated_model.h).
#include "hybridgait/modelfile/generated_model.h"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <utility>
#include <vector>

#include "file_model.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/expression.h"

namespace hybridgait::modelfile {

namespace {

using modelfile_internal::ModelEquations;

// A raw string literal of `text` with a delimiter that does not occur in it.
std::string RawLiteral(const std::string& text) {
  std::string delimiter = "toml";
  while (text.find(")" + delimiter + "\"") != std::string::npos) delimiter += "_";
  return "R\"" + delimiter + "(" + text + ")" + delimiter + "\"";
}

// The graph the file's text reads into must be the one the programs were generated from.
ModelEquations ReadGenerated(const GeneratedModelFile& file) {
  ModelEquations eq = modelfile_internal::ReadModelEquations(file.text, file.file_name);
  const size_t programs = modelfile_internal::ProgramOutputs(eq).size();
  if (eq.graph.size() != file.graph_size || Fingerprint(eq.graph) != file.fingerprint ||
      static_cast<size_t>(file.num_programs) != programs) {
    throw InvalidArgument(std::string(file.file_name) +
                          ": the plugin's generated code is of another expression graph than this "
                          "hybridgait reads from the file; regenerate the plugin "
                          "(hybridgait_add_model with the installed hybridgait-emit-cpp)");
  }
  return eq;
}

// `text` as the contents of a C++ string literal (quotes, backslashes and control characters
// escaped).
std::string Escaped(const std::string& text) {
  std::ostringstream os;
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      os << '\\' << c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      os << "\\" << std::oct << std::setw(3) << std::setfill('0') << static_cast<int>(c) << std::dec;
    } else {
      os << c;
    }
  }
  return os.str();
}

// The largest mass matrix whose factorization the fused flow map unrolls (n (n + 1) / 2 entries
// of its factor): beyond it the file model's loops are as fast.
constexpr int kMaxUnrolledCoordinates = 12;

// The whole double flow map of a file without contacts held by the discrete state (the flow
// program's `flow`, generated_model.h): the inputs as FileModel::Inputs fills them, the flow
// program's statements, M = L L^T and M ddq = h as FileModel's Cholesky loops compute them, term
// by term in the same order, but unrolled, with each term whose factor is a structural zero left
// out (an entry of M that is the constant 0, and the entries of L that only such entries and
// zeros of L feed), then the rates. A pivot that is not positive (or not finite) gives NaN
// accelerations, as the loops do. Empty for a file it does not apply to.
std::string EmitFusedFlow(const ModelEquations& eq, const std::vector<int>& flow_outputs) {
  const int n = eq.nq;
  if (eq.any_closed_given || n < 1 || n > kMaxUnrolledCoordinates) return "";
  const auto m = [&](int r, int c) { return eq.mass_matrix[static_cast<size_t>(r * n + c)]; };
  const auto zero = [&](int r, int c) {
    const Node& node = eq.graph.node(m(r, c));
    return node.op == Op::kConstant && node.value == 0.0;  // +0 or -0
  };
  // nz(i, j), i >= j: L(i, j) is not structurally zero.
  std::vector<char> pattern(static_cast<size_t>(n * n), 0);
  const auto nz = [&](int i, int j) -> char& { return pattern[static_cast<size_t>(i * n + j)]; };
  for (int j = 0; j < n; ++j) {
    nz(j, j) = 1;
    for (int i = j + 1; i < n; ++i) {
      bool any = !zero(i, j);
      for (int k = 0; k < j && !any; ++k) any = nz(i, k) && nz(j, k);
      nz(i, j) = any;
    }
  }
  const auto L = [](int i, int j) { return "L" + std::to_string(i) + "_" + std::to_string(j); };
  const auto t = [](int node) { return "t" + std::to_string(node); };
  std::ostringstream os;
  os << "void FusedFlow(double now, const double* y, const double* z, const double* p, "
        "double* dydt) {\n"
     << "  using T = double;\n"
     << "  using std::atan2; using std::cos; using std::exp; using std::log; using std::pow;\n"
     << "  using std::sin; using std::sqrt; using std::tan;\n"
     << "  namespace ops = hybridgait::modelfile::ops;\n"
     << "  (void)z; (void)p;\n"
     << "  const T in[" << eq.num_inputs() << "] = {now";
  for (int i = 0; i < eq.y.size(); ++i) os << ", y[" << i << "]";
  for (int i = 0; i < eq.z.size(); ++i) os << ", z[" << i << "]";
  for (int i = 0; i < eq.p.size(); ++i) os << ", p[" << i << "]";
  for (int c = 0; c < 3 * eq.nc; ++c) os << ", 0.0";  // contact forces and closed flags
  os << "};\n"
     << "  (void)in;\n"
     << EmitProgramStatements(eq.graph, flow_outputs);
  // (M's upper triangle is an output of the flow program that the factorization does not read.)
  for (int r = 0; r < n; ++r) {
    for (int c = r + 1; c < n; ++c) os << "  (void)" << t(m(r, c)) << ";\n";
  }
  os << "  bool ok = true;\n";
  for (int j = 0; j < n; ++j) {
    os << "  const T d" << j << " = " << t(m(j, j));
    for (int k = 0; k < j; ++k) {
      if (nz(j, k)) os << " - " << L(j, k) << " * " << L(j, k);
    }
    os << ";\n  ok = ok && d" << j << " > 0 && std::isfinite(d" << j << ");\n"
       << "  const T " << L(j, j) << " = sqrt(d" << j << ");\n";
    for (int i = j + 1; i < n; ++i) {
      if (!nz(i, j)) continue;
      os << "  const T " << L(i, j) << " = (" << (zero(i, j) ? "T(0.0)" : t(m(i, j)));
      for (int k = 0; k < j; ++k) {
        if (nz(i, k) && nz(j, k)) os << " - " << L(i, k) << " * " << L(j, k);
      }
      os << ") / " << L(j, j) << ";\n";
    }
  }
  for (int i = 0; i < n; ++i) {  // L b = h
    os << "  const T b" << i << " = (" << t(eq.forces[static_cast<size_t>(i)]);
    for (int k = 0; k < i; ++k) {
      if (nz(i, k)) os << " - " << L(i, k) << " * b" << k;
    }
    os << ") / " << L(i, i) << ";\n";
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T ddq = b
    os << "  const T x" << i << " = (b" << i;
    for (int k = i + 1; k < n; ++k) {
      if (nz(k, i)) os << " - " << L(k, i) << " * x" << k;
    }
    os << ") / " << L(i, i) << ";\n";
  }
  for (int i = 0; i < eq.y.size(); ++i) {
    const int r = eq.rate[static_cast<size_t>(i)];
    if (r >= 0) os << "  dydt[" << i << "] = " << t(r) << ";\n";
  }
  for (int i = 0; i < n; ++i) {
    os << "  dydt[" << eq.dq_state[static_cast<size_t>(i)] << "] = ok ? x" << i
       << " : std::numeric_limits<double>::quiet_NaN();\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace

std::unique_ptr<HybridModel> MakeGeneratedModel(const GeneratedModelFile& file) {
  return modelfile_internal::MakeModelOfFile(ReadGenerated(file), file.file_name, file.programs);
}

void RegisterGeneratedModel(PluginRegistrar& registrar, const GeneratedModelFile& file) {
  // Read once; every model made is a copy of these equations.
  auto eq = std::make_shared<const ModelEquations>(ReadGenerated(file));
  modelfile_internal::MakeModelOfFile(*eq, file.file_name, file.programs);  // the loader's checks
  const ModelDrawing drawing = eq->drawing ? *eq->drawing : ModelDrawing{};
  const std::string name = eq->name;
  registrar.Register(
      name,
      [eq, file] { return modelfile_internal::MakeModelOfFile(*eq, file.file_name, file.programs); },
      drawing);
}

std::string EmitModelFilePlugin(const std::string& path, const std::string& plugin_name) {
  const std::string text = modelfile_internal::ReadModelFileText(path);
  ModelEquations eq = modelfile_internal::ReadModelEquations(text, path);
  modelfile_internal::MakeModelOfFile(eq, path, nullptr);  // every check the loader makes
  const std::vector<std::vector<int>> programs = modelfile_internal::ProgramOutputs(eq);
  const int jet = modelfile_internal::JetSizeFor(eq.y.size());
  const std::string jet_type = "ceres::Jet<double, " + std::to_string(jet) + ">";
  const std::string file_name = std::filesystem::path(path).filename().string();

  std::ostringstream os;
  os << "// Generated by hybridgait-emit-cpp from " << file_name << " (model " << eq.name
     << "): its expression graph as straight-line C++, one function per program of the file\n"
     << "// model (hybridgait/modelfile/generated_model.h). Regenerated by the build; do not edit.\n"
     << "#include <cmath>\n#include <cstdint>\n#include <limits>\n\n"
     << "#include <ceres/jet.h>\n\n"
     << "#include \"hybridgait/core/plugin.h\"\n"
     << "#include \"hybridgait/modelfile/expression.h\"\n"
     << "#include \"hybridgait/modelfile/generated_model.h\"\n\n"
     << "namespace {\n\n";
  for (size_t k = 0; k < programs.size(); ++k) {
    os << EmitProgramCpp(eq.graph, programs[k], "Program" + std::to_string(k)) << "\n";
  }
  const std::string fused = EmitFusedFlow(eq, programs[modelfile_internal::kFlowProgram]);
  os << fused << (fused.empty() ? "" : "\n");
  os << "using Jet = " << jet_type << ";\n"
     << "const hybridgait::modelfile::GeneratedProgram kPrograms[] = {\n";
  for (size_t k = 0; k < programs.size(); ++k) {
    const std::string f = "&Program" + std::to_string(k);
    os << "    {" << f << "<double>";
    for (int size : {4, 8, 16, 32}) {
      os << ", " << (size == jet && modelfile_internal::ProgramRunsOverJets(static_cast<int>(k)) ? f + "<Jet>" : "nullptr");
    }
    if (k == modelfile_internal::kFlowProgram && !fused.empty()) os << ", &FusedFlow";
    os << "},\n";
  }
  os << "};\n\n"
     << "constexpr char kText[] = " << RawLiteral(text) << ";\n\n"
     << "const hybridgait::modelfile::GeneratedModelFile kFile{\"" << Escaped(file_name) << "\", kText, "
     << eq.graph.size() << ", " << Fingerprint(eq.graph) << "ull, " << programs.size()
     << ", kPrograms};\n\n"
     << "void RegisterModels(hybridgait::PluginRegistrar& registrar) {\n"
     << "  hybridgait::modelfile::RegisterGeneratedModel(registrar, kFile);\n"
     << "}\n\n"
     << "}  // namespace\n\n"
     << "HYBRIDGAIT_PLUGIN(\"" << Escaped(plugin_name) << "\", RegisterModels)\n";
  return os.str();
}

}  // namespace hybridgait::modelfile
