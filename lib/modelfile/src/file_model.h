// Internal to the modelfile layer: a hybrid model whose equations are nodes of an expression graph
// (what the reader builds from a model file), and its evaluation over double and ceres::Jet.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hybridgait/core/drawing.h"
#include "hybridgait/core/model.h"
#include "hybridgait/modelfile/expression.h"
#include "hybridgait/modelfile/generated_model.h"

namespace hybridgait::modelfile_internal {

using modelfile::Graph;
using modelfile::Program;

// Largest sizes a model file may declare (fixed so that evaluation needs no allocation).
inline constexpr int kMaxCoordinates = 12;
inline constexpr int kMaxContacts = 8;
inline constexpr int kMaxStates = 32;

// What the reader derives from a file: names and layouts, and the graph nodes of every equation.
// Graph inputs: 0 = t, then y, z, p, then per contact its ground force (x, y; nonzero only in
// event guards with the contact held) and whether it is closed (held by the discrete state; in a
// jump map: after the jump's impact); then (stride outputs only) y and z at the stride's start,
// y and z at its end (on the section), the stride's duration.
struct ModelEquations {
  std::string name, description;
  Layout y, z, p;
  std::vector<EventSpec> events;
  SectionSpec section;
  std::vector<OutputSpec> outputs;  // the model's own (stride_time comes first in HybridModel)

  Graph graph;
  int nq = 0;
  std::vector<int> q_state, dq_state;  // coordinate i and its rate: indices into y
  std::vector<int> mass_matrix;        // nq x nq nodes, row-major
  std::vector<int> forces;             // h: nq nodes (M ddq = h)
  std::vector<int> rate;               // ny nodes: dy/dt of every state (-1 for coordinate rates)
  std::vector<int> guard;              // ne nodes
  std::vector<int> active;             // ne nodes (nonzero: armed)
  struct Impact {
    bool present = false;
    std::vector<int> striking, held;  // contact indices
    // true: each held contact stays closed only with a pushing impulse, else is released
    // (complementarity); false: every held contact stays closed whatever the sign (Remy's jump
    // map, the built-in quadruped's remy_impacts).
    bool complementarity = true;
  };
  struct Jump {
    Impact impact;
    bool ends_stride = false;
    std::vector<std::pair<int, int>> y_assign;  // (state index, node)
    std::vector<std::pair<int, int>> z_assign;
  };
  std::vector<Jump> jumps;  // ne
  // Impact kinematics: contact Jacobians (nc x 2 x nq nodes, row-major per contact), the
  // bodies' mass-weighted translation Jacobian sum m_b J_b (2 x nq) and total mass, for a free
  // planar translation added to the coordinates at impacts (`floating_base`).
  bool floating_base = false;
  int nc = 0;
  std::vector<int> contact_jacobian;
  std::vector<int> translation_jacobian;
  int total_mass = -1;
  // Contacts held closed by the discrete state (held_contacts.cc): per contact its `closed`
  // node (an expression of discrete states and parameters; nonzero: held, constant 0 without
  // one), whether it has one, and its velocity-product acceleration dJ/dt dq (2 nodes per contact,
  // x then y). While held, the flow keeps the contact point at rest: M q'' = h + J^T lambda,
  // J q'' + dJ/dt dq = 0.
  std::vector<int> contact_closed;
  std::vector<char> contact_closed_given;
  std::vector<int> contact_bias;
  bool any_closed_given = false;
  bool guards_use_forces = false;  // some guard reads a contact force
  std::vector<std::pair<int, int>> dependent;  // (state index, node)
  std::vector<int> output_values;              // one node per kSum output of `outputs`
  int energy = -1;
  std::shared_ptr<const ModelDrawing> drawing;  // from [drawing]; null if the file has none
  // [[conditions]]: nonzero where they hold; `parameters` are those each uses (indices into p).
  struct Condition {
    std::string name, text, fix;
    int node = -1;
    std::vector<int> parameters;
  };
  std::vector<Condition> conditions;

  int num_inputs() const { return 1 + y.size() + z.size() + p.size() + 3 * nc; }
  int num_output_inputs() const { return num_inputs() + 2 * (y.size() + z.size()) + 1; }
  int InputOfY(int i) const { return 1 + i; }
  int InputOfZ(int i) const { return 1 + y.size() + i; }
  int InputOfP(int i) const { return 1 + y.size() + z.size() + i; }
  int InputOfForce(int contact, int row) const { return 1 + y.size() + z.size() + p.size() + 2 * contact + row; }
  int InputOfClosed(int contact) const { return 1 + y.size() + z.size() + p.size() + 2 * nc + contact; }
  int InputOfStartY(int i) const { return num_inputs() + i; }
  int InputOfStartZ(int i) const { return num_inputs() + y.size() + i; }
  int InputOfEndY(int i) const { return num_inputs() + y.size() + z.size() + i; }
  int InputOfEndZ(int i) const { return num_inputs() + 2 * y.size() + z.size() + i; }
  int InputOfDuration() const { return num_inputs() + 2 * (y.size() + z.size()); }
};

// Whether the mass matrix at (y, z, p) is positive definite (the reader's check at the defaults).
bool MassMatrixPositiveDefinite(const ModelEquations& eq, const double* y, const double* z,
                                const double* p);

// The programs a file model runs (indexed by ProgramId, then one per event's jump map): each is
// the list of graph nodes it computes. hybridgait-emit-cpp compiles them in this order.
enum ProgramId {
  kFlowProgram,      // mass matrix, forces, rates
  kGuardProgram,     // event functions
  kActiveProgram,    // which events are armed (double only)
  kImpactProgram,    // mass matrix, contact and translation Jacobians, total mass
  kCompleteProgram,  // the section's dependent coordinates
  kOutputProgram,    // stride outputs (double only)
  kEnergyProgram,    // mechanical energy (double only)
  kClosedProgram,    // which contacts the discrete state holds
  kHeldProgram,      // the held contacts' Jacobians and velocity-product terms
  kFirstJumpProgram,
};
std::vector<std::vector<int>> ProgramOutputs(const ModelEquations& eq);
// Whether program `id` also runs over Jets (the exact Jacobians).
inline bool ProgramRunsOverJets(int id) {
  return id != kActiveProgram && id != kOutputProgram && id != kEnergyProgram;
}
// The Jet size the file model's exact Jacobians use for `ny` continuous states.
inline int JetSizeFor(int ny) { return ny <= 4 ? 4 : ny <= 8 ? 8 : ny <= 16 ? 16 : kMaxStates; }

// `generated`: compiled programs (one per ProgramOutputs entry) run instead of the graph's, or null.
std::unique_ptr<HybridModel> MakeFileModel(ModelEquations equations,
                                           const modelfile::GeneratedProgram* generated = nullptr);

// The text of the model file at `path` (InvalidArgument naming the path if it cannot be read).
std::string ReadModelFileText(const std::string& path);
// The equations of a model file's text (throws InvalidArgument, FILE:LINE), and its model
// (MakeFileModel, a failure named after the file).
ModelEquations ReadModelEquations(std::string_view text, const std::string& file_name);
std::unique_ptr<HybridModel> MakeModelOfFile(ModelEquations equations, const std::string& file_name,
                                             const modelfile::GeneratedProgram* generated);

// The drawing of a model made by MakeFileModel from equations with one; nullptr otherwise.
const ModelDrawing* DrawingOfFileModel(const HybridModel& model);

}  // namespace hybridgait::modelfile_internal
