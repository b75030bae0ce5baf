// A model file's hybrid model: the graph's programs evaluated over double (the hot path) and
// ceres::Jet<double, N> (the exact Jacobians), with the mass matrix factorized at every call.
//
// Every program writes into a per-thread buffer that grows on the first call of a thread and is
// reused afterwards, so the flow, guards and jump maps allocate nothing once running. Matrices are
// factorized by plain Cholesky loops in a per-thread workspace sized for the largest
// model (kMaxCoordinates, kMaxContacts).
#include "file_model.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include <ceres/jet.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/scalar.h"
#include "parameter_conditions.h"

namespace hybridgait::modelfile_internal {

namespace {

constexpr int kMaxFloating = kMaxCoordinates + 2;
constexpr int kMaxConstraints = 2 * kMaxContacts;
// Relative tolerance of the impact's complementarity checks (as the multibody layer's).
constexpr double kComplementarityTol = 1e-10;
// Workspace of one impact: M, u, A, M^-1 A^T, S, lambda, x (row-major dense blocks).
constexpr size_t kImpactWorkspace =
    kMaxFloating * kMaxFloating + 2 * kMaxFloating +
    2 * kMaxConstraints * kMaxFloating + kMaxConstraints * kMaxConstraints + kMaxConstraints;

// In-place Cholesky factorization A = L L^T of the symmetric n x n matrix A (row-major; L is left
// in the lower triangle). False if A is not positive definite (or not finite). Plain loops: the
// matrices are small, and the code is compiled once per scalar type.
template <typename T>
bool Cholesky(T* A, int n) {
  using std::sqrt;
  for (int j = 0; j < n; ++j) {
    T d = A[j * n + j];
    for (int k = 0; k < j; ++k) d -= A[j * n + k] * A[j * n + k];
    const double dv = ScalarValue(d);
    if (!(dv > 0) || !std::isfinite(dv)) return false;
    const T l = sqrt(d);
    A[j * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      T s = A[i * n + j];
      for (int k = 0; k < j; ++k) s -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = s / l;
    }
  }
  return true;
}
// Solves L L^T x = b in place (b becomes x), L from Cholesky().
template <typename T>
void CholeskySolve(const T* L, int n, T* b) {
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k) b[i] -= L[i * n + k] * b[k];
    b[i] /= L[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) b[i] -= L[k * n + i] * b[k];
    b[i] /= L[i * n + i];
  }
}

// With L the Cholesky factor of the n x n matrix M and k constraint rows A (k x n, row-major):
// solves (A M^-1 A^T) lambda = r, r given in lam (lambda replaces it), and adds M^-1 A^T lambda to
// x. W (M^-1 A^T, one column of n per row of A) and S (k x k) are workspaces. False if A M^-1 A^T
// is singular (dependent constraints).
template <typename T>
bool AddConstraintCorrection(const T* L, int n, const T* A, int k, T* W, T* S, T* lam, T* x) {
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < n; ++i) W[j * n + i] = A[j * n + i];
    CholeskySolve(L, n, W + j * n);
  }
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      T s = T(0.0);
      for (int col = 0; col < n; ++col) s += A[i * n + col] * W[j * n + col];
      S[i * k + j] = s;
    }
  }
  if (!Cholesky(S, k)) return false;
  CholeskySolve(S, k, lam);
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < n; ++i) x[i] += W[j * n + i] * lam[j];
  }
  return true;
}

// A per-thread buffer of at least n scalars (slot: independent buffers used at the same time).
template <typename T>
T* Scratch(int slot, size_t n) {
  static thread_local std::vector<T> buffers[5];
  std::vector<T>& b = buffers[slot];
  if (b.size() < n) b.resize(n);
  return b.data();
}

template <typename T>
T Nan() {
  return T(std::numeric_limits<double>::quiet_NaN());
}

class FileModel final : public HybridModel {
 public:
  FileModel(ModelEquations eq, const modelfile::GeneratedProgram* generated)
      : HybridModel(eq.name, eq.description, eq.y, eq.z, eq.p, eq.events, eq.section, eq.outputs),
        eq_(std::move(eq)),
        generated_(generated),
        fused_flow_(generated != nullptr ? generated[kFlowProgram].flow : nullptr) {
    for (const std::vector<int>& outputs : ProgramOutputs(eq_)) programs_.emplace_back(eq_.graph, outputs);
    std::vector<int> conditions;
    for (const auto& c : eq_.conditions) conditions.push_back(c.node);
    conditions_ = Program(eq_.graph, conditions);
    buffer_ = static_cast<size_t>(eq_.graph.size());
  }

  const ModelEquations& equations() const { return eq_; }

  void CheckParameters(const double* p) const override {
    HybridModel::CheckParameters(p);  // finiteness and each parameter's bounds
    if (!eq_.conditions.empty()) CheckConditions(eq_, conditions_, p);
  }

  void FlowMap(double t, const double* y, const double* z, const double* p,
               double* dydt) const override {
    if (fused_flow_ != nullptr) return fused_flow_(t, y, z, p, dydt);
    Flow<double>(t, y, z, p, dydt);
  }
  // With a generated flow map: that function behind one call, without the virtual FlowMap.
  BoundFlowFunction BoundFlow() const override {
    if (fused_flow_ == nullptr) return nullptr;
    return [](double t, const double* y, double* dydt, void* binding) {
      const auto& b = *static_cast<const FlowBinding*>(binding);
      static_cast<const FileModel*>(b.model)->fused_flow_(t, y, b.z, b.p, dydt);
      return 0;
    };
  }
  void EventFunctions(double t, const double* y, const double* z, const double* p,
                      double* g) const override {
    Guards<double>(t, y, z, p, g);
  }
  bool EventActive(int event, double t, const double* y, const double* z,
                   const double* p) const override {
    double* in = Inputs<double>(0, t, y, z, p);
    double* v = Scratch<double>(1, buffer_);
    Run(kActiveProgram, in, v);
    return v[eq_.active[static_cast<size_t>(event)]] != 0;
  }
  bool JumpMap(int event, double t, const double* y_minus, const double* z_minus,
               const double* p, double* y_plus, double* z_plus) const override {
    return Jump<double>(event, t, y_minus, z_minus, p, y_plus, z_plus);
  }
  void CompleteSection(const double* y_in, const double* z, const double* p,
                       double* y_out) const override {
    Complete<double>(y_in, z, p, y_out);
  }

  void FlowJacobian(double t, const double* y, const double* z, const double* p, double* dydt,
                    double* dfdy) const override {
    WithJet([&](auto tag) {
      using J = typename decltype(tag)::type;
      J* yj = Seed<J>(y);
      J* fj = Scratch<J>(2, static_cast<size_t>(2 * ny()) + 1) + ny();
      Flow<J>(t, yj, z, p, fj);
      Extract(fj, ny(), dydt, dfdy);
    });
  }
  void EventGradient(int event, double t, const double* y, const double* z, const double* p,
                     double* g, double* dgdy) const override {
    WithJet([&](auto tag) {
      using J = typename decltype(tag)::type;
      J* yj = Seed<J>(y);
      J* gj = Scratch<J>(2, static_cast<size_t>(ny() + ne())) + ny();
      Guards<J>(t, yj, z, p, gj);
      *g = gj[event].a;
      for (int i = 0; i < ny(); ++i) dgdy[i] = gj[event].v[i];
    });
  }
  bool JumpJacobian(int event, double t, const double* y_minus, const double* z_minus,
                    const double* p, double* y_plus, double* z_plus,
                    double* dyplus_dyminus) const override {
    bool ends = false;
    WithJet([&](auto tag) {
      using J = typename decltype(tag)::type;
      J* yj = Seed<J>(y_minus);
      J* oj = Scratch<J>(2, static_cast<size_t>(2 * ny())) + ny();
      ends = Jump<J>(event, t, yj, z_minus, p, oj, z_plus);
      Extract(oj, ny(), y_plus, dyplus_dyminus);
    });
    return ends;
  }
  void CompleteSectionJacobian(const double* y_in, const double* z, const double* p,
                               double* y_out, double* dyout_dyin) const override {
    WithJet([&](auto tag) {
      using J = typename decltype(tag)::type;
      J* yj = Seed<J>(y_in);
      J* oj = Scratch<J>(2, static_cast<size_t>(2 * ny())) + ny();
      Complete<J>(yj, z, p, oj);
      Extract(oj, ny(), y_out, dyout_dyin);
    });
  }

  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override {
    if (eq_.energy < 0) return std::nullopt;
    double* in = Inputs<double>(0, 0.0, y, z, p);
    double* v = Scratch<double>(1, buffer_);
    Run(kEnergyProgram, in, v);
    return v[eq_.energy];
  }

  void StrideOutputs(const StrideEnds& s, double* values) const override {
    if (eq_.output_values.empty()) return;
    const int ni = eq_.num_output_inputs();
    double* in = Scratch<double>(0, static_cast<size_t>(ni));
    for (int i = 0; i < ni; ++i) in[i] = 0;
    for (int i = 0; i < ny(); ++i) {
      in[static_cast<size_t>(eq_.InputOfY(i))] = s.y_minus[i];
      in[static_cast<size_t>(eq_.InputOfStartY(i))] = s.y_start[i];
      in[static_cast<size_t>(eq_.InputOfEndY(i))] = s.y_end[i];
    }
    for (int i = 0; i < nz(); ++i) {
      in[static_cast<size_t>(eq_.InputOfZ(i))] = s.z_minus[i];
      in[static_cast<size_t>(eq_.InputOfStartZ(i))] = s.z_start[i];
      in[static_cast<size_t>(eq_.InputOfEndZ(i))] = s.z_end[i];
    }
    for (int i = 0; i < np(); ++i) in[static_cast<size_t>(eq_.InputOfP(i))] = s.p[i];
    in[static_cast<size_t>(eq_.InputOfDuration())] = s.duration;
    double* v = Scratch<double>(1, buffer_);
    Run(kOutputProgram, in, v);
    // values[0] is the stride time; the kSum outputs follow in the order of `outputs`.
    size_t k = 0;
    for (size_t o = 0; o < eq_.outputs.size(); ++o) {
      if (eq_.outputs[o].combine != OutputSpec::Combine::kSum) continue;
      values[o + 1] = v[static_cast<size_t>(eq_.output_values[k++])];
    }
  }

  // ---- Templated bodies ----

  template <typename T>
  T* Inputs(int slot, double t, const T* y, const double* z, const double* p) const {
    T* in = Scratch<T>(slot, static_cast<size_t>(eq_.num_inputs()));
    in[0] = T(t);
    for (int i = 0; i < ny(); ++i) in[eq_.InputOfY(i)] = y[i];
    for (int i = 0; i < nz(); ++i) in[eq_.InputOfZ(i)] = T(z[i]);
    for (int i = 0; i < np(); ++i) in[eq_.InputOfP(i)] = T(p[i]);
    for (int c = 0; c < eq_.nc; ++c) {
      in[eq_.InputOfForce(c, 0)] = in[eq_.InputOfForce(c, 1)] = in[eq_.InputOfClosed(c)] = T(0.0);
    }
    if (eq_.any_closed_given) {
      // The contacts held by the discrete state (their expressions read only z and p).
      T* v = Scratch<T>(1, buffer_);
      Run(kClosedProgram, in, v);
      for (int c = 0; c < eq_.nc; ++c) {
        in[eq_.InputOfClosed(c)] = T(ScalarValue(v[eq_.contact_closed[static_cast<size_t>(c)]]) != 0 ? 1.0 : 0.0);
      }
    }
    return in;
  }

  // With the contacts held by the discrete state closed: their ground forces lambda (written into
  // the inputs `in`) and, from M's Cholesky factor L and ddq0 = M^-1 h, the constrained
  // accelerations ddq (in place of ddq0): M ddq = h + J^T lambda, J ddq + dJ/dt dq = 0.
  // False if J M^-1 J^T is singular (the held contacts' constraints are dependent).
  template <typename T>
  bool HeldContacts(T* in, const T* L, T* ddq) const {
    int held[kMaxContacts];
    int nh = 0;
    for (int c = 0; c < eq_.nc; ++c) {
      if (ScalarValue(in[eq_.InputOfClosed(c)]) != 0) held[nh++] = c;
    }
    if (nh == 0) return true;
    const int n = eq_.nq, k = 2 * nh;
    T* v = Scratch<T>(1, buffer_);
    Run(kHeldProgram, in, v);
    T* A = Scratch<T>(3, static_cast<size_t>(k * n + k * n + k * k + k));
    T* W = A + k * n;  // M^-1 A^T, one column of n per constraint
    T* S = W + k * n;  // A M^-1 A^T
    T* lam = S + k * k;
    for (int i = 0; i < nh; ++i) {
      for (int r = 0; r < 2; ++r) {
        const int row = 2 * i + r;
        for (int col = 0; col < n; ++col) {
          A[row * n + col] = v[eq_.contact_jacobian[static_cast<size_t>((held[i] * 2 + r) * n + col)]];
        }
        lam[row] = -v[eq_.contact_bias[static_cast<size_t>(held[i] * 2 + r)]];
        for (int col = 0; col < n; ++col) lam[row] -= A[row * n + col] * ddq[col];
      }
    }
    if (!AddConstraintCorrection(L, n, A, k, W, S, lam, ddq)) return false;
    for (int i = 0; i < nh; ++i) {
      in[eq_.InputOfForce(held[i], 0)] = lam[2 * i];
      in[eq_.InputOfForce(held[i], 1)] = lam[2 * i + 1];
    }
    return true;
  }

  template <typename T>
  bool AnyHeld(const T* in) const {
    for (int c = 0; c < eq_.nc; ++c) {
      if (ScalarValue(in[eq_.InputOfClosed(c)]) != 0) return true;
    }
    return false;
  }

  // M's Cholesky factor and ddq = M^-1 h (unconstrained) into M, h from the values v of flow_.
  template <typename T>
  bool Unconstrained(const T* v, T* M, T* h) const {
    const int n = eq_.nq;
    for (int r = 0; r < n; ++r) {
      h[r] = v[eq_.forces[static_cast<size_t>(r)]];
      for (int c = 0; c < n; ++c) M[r * n + c] = v[eq_.mass_matrix[static_cast<size_t>(r * n + c)]];
    }
    if (!Cholesky(M, n)) return false;
    CholeskySolve(M, n, h);
    return true;
  }

  template <typename T>
  void Flow(double t, const T* y, const double* z, const double* p, T* dydt) const {
    T* in = Inputs<T>(0, t, y, z, p);
    T* v = Scratch<T>(1, buffer_);
    Run(kFlowProgram, in, v);
    const int n = eq_.nq;
    T* M = Scratch<T>(4, static_cast<size_t>(n * n + n));
    T* h = M + n * n;
    bool ok = Unconstrained(v, M, h);  // h becomes ddq
    if (ok && eq_.any_closed_given) ok = HeldContacts(in, M, h);
    for (int i = 0; i < ny(); ++i) {
      const int r = eq_.rate[static_cast<size_t>(i)];
      if (r >= 0) dydt[i] = v[r];
    }
    for (int i = 0; i < n; ++i) {
      dydt[eq_.dq_state[static_cast<size_t>(i)]] = ok ? h[i] : Nan<T>();
    }
  }

  template <typename T>
  void Guards(double t, const T* y, const double* z, const double* p, T* g) const {
    T* in = Inputs<T>(0, t, y, z, p);
    T* v = Scratch<T>(1, buffer_);
    if (eq_.guards_use_forces && AnyHeld(in)) {
      // The held contacts' forces, from the constrained dynamics.
      Run(kFlowProgram, in, v);
      const int n = eq_.nq;
      T* M = Scratch<T>(4, static_cast<size_t>(n * n + n));
      if (!Unconstrained(v, M, M + n * n) || !HeldContacts(in, M, M + n * n)) {
        for (int c = 0; c < eq_.nc; ++c) in[eq_.InputOfForce(c, 0)] = in[eq_.InputOfForce(c, 1)] = Nan<T>();
      }
    }
    Run(kGuardProgram, in, v);
    for (int e = 0; e < ne(); ++e) g[e] = v[eq_.guard[static_cast<size_t>(e)]];
  }

  // The impact of `jump` at state y: writes the post-impact coordinate rates into y (in place)
  // and, per contact, whether it is closed after the impact into closed_after (a struck contact
  // is, a held one if it stays; a held contact with a `closed` expression takes part only if
  // that holds before the impact; the others keep their state). Returns false if no contact set
  // is consistent or the matrices are singular.
  template <typename T>
  bool Impact(const ModelEquations::Jump& jump, double t, T* y, const double* z,
              const double* p, double* closed_after) const {
    T* in = Inputs<T>(0, t, y, z, p);
    int held_buf[kMaxContacts];
    int nheld = 0;
    for (int c = 0; c < eq_.nc; ++c) closed_after[c] = ScalarValue(in[eq_.InputOfClosed(c)]);
    for (int c : jump.impact.held) {
      if (!eq_.contact_closed_given[static_cast<size_t>(c)] || closed_after[c] != 0) held_buf[nheld++] = c;
    }
    for (int c : jump.impact.held) closed_after[c] = 0;
    for (int c : jump.impact.striking) closed_after[c] = 1;
    T* v = Scratch<T>(1, buffer_);
    Run(kImpactProgram, in, v);
    const int n = eq_.nq;
    const int off = eq_.floating_base ? 2 : 0;
    const int nf = n + off;
    T* w = Scratch<T>(4, kImpactWorkspace);
    T* M = w;                                   // nf x nf, then its Cholesky factor
    T* u = M + kMaxFloating * kMaxFloating;     // pre-impact velocities
    T* x = u + kMaxFloating;                    // post-impact velocities
    T* A = x + kMaxFloating;                    // k x nf constraint rows
    T* W = A + kMaxConstraints * kMaxFloating;  // nf x k: M^-1 A^T (column-major)
    T* S = W + kMaxConstraints * kMaxFloating;  // k x k: A M^-1 A^T
    T* lam = S + kMaxConstraints * kMaxConstraints;
    for (int i = 0; i < nf * nf; ++i) M[i] = T(0.0);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        M[(off + r) * nf + off + c] = v[eq_.mass_matrix[static_cast<size_t>(r * n + c)]];
      }
    }
    if (eq_.floating_base) {
      const T mt = v[eq_.total_mass];
      M[0] = mt;
      M[nf + 1] = mt;
      for (int k = 0; k < 2; ++k) {
        for (int c = 0; c < n; ++c) {
          const T s = v[eq_.translation_jacobian[static_cast<size_t>(k * n + c)]];
          M[k * nf + off + c] = s;
          M[(off + c) * nf + k] = s;
        }
      }
    }
    const auto jac = [&](int contact, int row, int col) -> T {
      if (col < off) return T(row == col ? 1.0 : 0.0);
      return v[eq_.contact_jacobian[static_cast<size_t>((contact * 2 + row) * n + col - off)]];
    };
    if (!Cholesky(M, nf)) return false;
    for (int i = 0; i < off; ++i) u[i] = T(0.0);
    for (int i = 0; i < n; ++i) u[off + i] = y[eq_.dq_state[static_cast<size_t>(i)]];

    double vscale = 0;
    for (int c = 0; c < eq_.nc; ++c) {
      for (int r = 0; r < 2; ++r) {
        T vc = T(0.0);
        for (int k = 0; k < nf; ++k) vc += jac(c, r, k) * u[k];
        vscale = std::fmax(vscale, std::fabs(ScalarValue(vc)));
      }
    }
    const int* held = held_buf;
    const int nh = nheld;
    const int nstrike = static_cast<int>(jump.impact.striking.size());
    // Without complementarity only the set with every held contact closed is tried, and taken
    // whatever the signs.
    const int fewest = jump.impact.complementarity ? 0 : nh;
    for (int keep = nh; keep >= fewest; --keep) {
      for (std::uint32_t sub = (1u << nh) - 1;; --sub) {
        if (__builtin_popcount(sub) == keep && Solve(jump, held, nh, sub, nf, jac, M, u, A, W, S, lam, x)) {
          // Complementarity: held contacts kept must push, released ones must separate.
          const int k = 2 * (nstrike + keep);
          double lscale = 0;
          for (int i = 0; i < k; ++i) lscale = std::fmax(lscale, std::fabs(ScalarValue(lam[i])));
          bool consistent = true;
          if (!jump.impact.complementarity) {
            for (int i = 0; i < n; ++i) y[eq_.dq_state[static_cast<size_t>(i)]] = x[off + i];
            for (int hh = 0; hh < nh; ++hh) closed_after[held[hh]] = 1;
            return true;
          }
          int pos = nstrike;
          for (int hh = 0; hh < nh && consistent; ++hh) {
            if (sub & (1u << hh)) {
              consistent = ScalarValue(lam[2 * pos + 1]) >= -kComplementarityTol * lscale;
              ++pos;
            } else {
              T vy = T(0.0);
              for (int col = 0; col < nf; ++col) vy += jac(held[hh], 1, col) * x[col];
              consistent = ScalarValue(vy) >= -kComplementarityTol * vscale;
            }
          }
          if (consistent) {
            for (int i = 0; i < n; ++i) y[eq_.dq_state[static_cast<size_t>(i)]] = x[off + i];
            for (int hh = 0; hh < nh; ++hh) closed_after[held[hh]] = (sub & (1u << hh)) ? 1 : 0;
            return true;
          }
        }
        if (sub == 0) break;
      }
    }
    return false;
  }

  // The plastic impact with the striking contacts and the held ones (held[0..nh)) in `sub` at rest:
  // x = u + M^-1 A^T lambda, A x = 0. M holds M's Cholesky factor. False if the constraints'
  // matrix A M^-1 A^T is singular.
  template <typename T, typename Jac>
  bool Solve(const ModelEquations::Jump& jump, const int* held, int nh, std::uint32_t sub,
             int nf, const Jac& jac, const T* L, const T* u, T* A, T* W, T* S, T* lam, T* x) const {
    int contacts[kMaxContacts];
    int ns = 0;
    for (int c : jump.impact.striking) contacts[ns++] = c;
    for (int h = 0; h < nh; ++h) {
      if (sub & (1u << h)) contacts[ns++] = held[h];
    }
    const int k = 2 * ns;
    for (int i = 0; i < nf; ++i) x[i] = u[i];
    if (k == 0) return true;
    for (int i = 0; i < ns; ++i) {
      for (int r = 0; r < 2; ++r) {
        for (int col = 0; col < nf; ++col) A[(2 * i + r) * nf + col] = jac(contacts[i], r, col);
      }
    }
    for (int i = 0; i < k; ++i) {
      lam[i] = T(0.0);
      for (int col = 0; col < nf; ++col) lam[i] -= A[i * nf + col] * u[col];
    }
    return AddConstraintCorrection(L, nf, A, k, W, S, lam, x);
  }

  template <typename T>
  bool Jump(int event, double t, const T* y_minus, const double* z_minus, const double* p,
            T* y_plus, double* z_plus) const {
    const ModelEquations::Jump& jump = eq_.jumps[static_cast<size_t>(event)];
    T* y = Scratch<T>(3, static_cast<size_t>(ny()));  // y_plus may alias y_minus
    for (int i = 0; i < ny(); ++i) y[i] = y_minus[i];
    for (int i = 0; i < nz(); ++i) z_plus[i] = z_minus[i];
    double closed_after[kMaxContacts];
    if (jump.impact.present && !Impact<T>(jump, t, y, z_minus, p, closed_after)) {
      for (int i = 0; i < ny(); ++i) y_plus[i] = Nan<T>();
      return jump.ends_stride;
    }
    T* in = Inputs<T>(0, t, y, z_minus, p);
    if (jump.impact.present) {
      for (int c = 0; c < eq_.nc; ++c) in[eq_.InputOfClosed(c)] = T(closed_after[c]);
    }
    T* v = Scratch<T>(1, buffer_);
    Run(kFirstJumpProgram + event, in, v);
    for (int i = 0; i < ny(); ++i) y_plus[i] = y[i];
    for (const auto& a : jump.y_assign) y_plus[a.first] = v[a.second];
    for (const auto& a : jump.z_assign) z_plus[a.first] = ScalarValue(v[a.second]);
    return jump.ends_stride;
  }

  template <typename T>
  void Complete(const T* y_in, const double* z, const double* p, T* y_out) const {
    T* in = Inputs<T>(0, 0.0, y_in, z, p);
    T* v = Scratch<T>(1, buffer_);
    Run(kCompleteProgram, in, v);
    for (int i = 0; i < ny(); ++i) y_out[i] = y_in[i];
    for (const auto& d : eq_.dependent) y_out[d.first] = v[d.second];
  }

 private:
  template <typename J>
  struct Tag {
    using type = J;
  };
  // Calls f with the Jet type of the smallest supported size >= ny (a few sizes: each is a
  // compiled copy of the model's evaluation; unused derivative components stay zero).
  template <typename F>
  void WithJet(F&& f) const {
    const int n = ny();
    if (n <= 4) return f(Tag<ceres::Jet<double, 4>>{});
    if (n <= 8) return f(Tag<ceres::Jet<double, 8>>{});
    if (n <= 16) return f(Tag<ceres::Jet<double, 16>>{});
    return f(Tag<ceres::Jet<double, kMaxStates>>{});
  }
  template <typename J>
  J* Seed(const double* y) const {
    J* yj = Scratch<J>(2, static_cast<size_t>(2 * ny() + ne() + 1));
    for (int i = 0; i < ny(); ++i) yj[i] = J(y[i], i);
    return yj;
  }
  template <typename J>
  static void Extract(const J* j, int n, double* value, double* jac) {
    for (int r = 0; r < n; ++r) {
      value[r] = j[r].a;
      for (int c = 0; c < n; ++c) jac[r + c * n] = j[r].v[c];
    }
  }

  // Program `id` over `in` into `v`: its compiled function where there is one for T, else the
  // graph's instructions.
  template <typename T>
  void Run(int id, const T* in, T* v) const {
    if (generated_ != nullptr) {
      if (const auto f = Compiled(generated_[id], in)) return f(in, v);
    }
    programs_[static_cast<size_t>(id)].Run(in, v);
  }
  static auto Compiled(const modelfile::GeneratedProgram& g, const double*) { return g.run; }
  static auto Compiled(const modelfile::GeneratedProgram& g, const ceres::Jet<double, 4>*) { return g.run_jet4; }
  static auto Compiled(const modelfile::GeneratedProgram& g, const ceres::Jet<double, 8>*) { return g.run_jet8; }
  static auto Compiled(const modelfile::GeneratedProgram& g, const ceres::Jet<double, 16>*) { return g.run_jet16; }
  static auto Compiled(const modelfile::GeneratedProgram& g, const ceres::Jet<double, kMaxStates>*) { return g.run_jet32; }

  ModelEquations eq_;
  const modelfile::GeneratedProgram* generated_;
  decltype(modelfile::GeneratedProgram::flow) fused_flow_;  // null: Flow<double>
  std::vector<Program> programs_;  // indexed by ProgramId
  Program conditions_;
  size_t buffer_ = 0;
};

}  // namespace

bool MassMatrixPositiveDefinite(const ModelEquations& eq, const double* y, const double* z,
                                const double* p) {
  const Program prog(eq.graph, eq.mass_matrix);
  std::vector<double> in(static_cast<size_t>(eq.num_inputs()), 0.0);
  for (int i = 0; i < eq.y.size(); ++i) in[static_cast<size_t>(eq.InputOfY(i))] = y[i];
  for (int i = 0; i < eq.z.size(); ++i) in[static_cast<size_t>(eq.InputOfZ(i))] = z[i];
  for (int i = 0; i < eq.p.size(); ++i) in[static_cast<size_t>(eq.InputOfP(i))] = p[i];
  std::vector<double> v(static_cast<size_t>(eq.graph.size()));
  prog.Run(in.data(), v.data());
  const int n = eq.nq;
  std::vector<double> M(static_cast<size_t>(n * n));
  for (int i = 0; i < n * n; ++i) M[static_cast<size_t>(i)] = v[static_cast<size_t>(eq.mass_matrix[static_cast<size_t>(i)])];
  return Cholesky(M.data(), n);
}

std::vector<std::vector<int>> ProgramOutputs(const ModelEquations& eq) {
  std::vector<std::vector<int>> programs(kFirstJumpProgram);
  std::vector<int>& flow = programs[kFlowProgram];
  flow = eq.mass_matrix;
  flow.insert(flow.end(), eq.forces.begin(), eq.forces.end());
  for (int r : eq.rate) {
    if (r >= 0) flow.push_back(r);
  }
  programs[kGuardProgram] = eq.guard;
  programs[kActiveProgram] = eq.active;
  std::vector<int>& impact = programs[kImpactProgram];
  impact = eq.mass_matrix;
  impact.insert(impact.end(), eq.contact_jacobian.begin(), eq.contact_jacobian.end());
  impact.insert(impact.end(), eq.translation_jacobian.begin(), eq.translation_jacobian.end());
  if (eq.total_mass >= 0) impact.push_back(eq.total_mass);
  for (const auto& d : eq.dependent) programs[kCompleteProgram].push_back(d.second);
  programs[kOutputProgram] = eq.output_values;
  if (eq.energy >= 0) programs[kEnergyProgram] = {eq.energy};
  if (eq.any_closed_given) {
    programs[kClosedProgram] = eq.contact_closed;
    std::vector<int>& held = programs[kHeldProgram];
    held = eq.contact_jacobian;
    held.insert(held.end(), eq.contact_bias.begin(), eq.contact_bias.end());
  }
  for (const ModelEquations::Jump& j : eq.jumps) {
    std::vector<int> out;
    for (const auto& a : j.y_assign) out.push_back(a.second);
    for (const auto& a : j.z_assign) out.push_back(a.second);
    programs.push_back(std::move(out));
  }
  return programs;
}

std::unique_ptr<HybridModel> MakeFileModel(ModelEquations equations,
                                           const modelfile::GeneratedProgram* generated) {
  return std::make_unique<FileModel>(std::move(equations), generated);
}

const ModelDrawing* DrawingOfFileModel(const HybridModel& model) {
  const auto* file_model = dynamic_cast<const FileModel*>(&model);
  return file_model != nullptr ? file_model->equations().drawing.get() : nullptr;
}

}  // namespace hybridgait::modelfile_internal
