// Build-time code generation for the multibody layer's double-precision hot path.
//
// A tracing scalar, Sym, records every arithmetic operation of an evaluation as a node of an
// expression graph. Nodes are hash-consed (an operation on the same operands is the same node:
// common subexpressions are shared), and exact identities are folded as they are built (x + 0,
// x * 1, x * 0, x - x, double negation, operations on constants), so that the structural zeros of
// the Taylor2 derivatives (a coordinate's gradient is a unit vector, most products have zero
// terms) vanish. GenerateDynamics<K>() runs the mechanism's own templated kinematics once with
// Taylor2<Sym, NQ> seeded with symbolic q and dq, and the layer's own assembly of M, h and the
// contact kinematics (Multibody<K>::Assemble*; TraceMechanism, shared with derivatives.h), then
// writes the live part of the graph as straight-line C++: the definitions of
// GeneratedDynamics<K>::Evaluate and EvaluateWithContacts (generated.h); and from a trace of the
// mechanism's Contacts alone, ContactHeights (the guards' contact heights: the dead x coordinates
// are not written). Since the graph mirrors the generic path's operations one for one (only exact
// identities are folded), the generated code computes what the generic path computes.
//
// Parameters stay runtime inputs. The kinematics read the parameters as doubles, so the tracer
// hands them "marker" values: p[i] = 2^1000 (1 + (i + 1) / 128), huge and exactly representable,
// which Sym recognises (with either sign) when a double enters the graph and turns into the input
// p[i]. A double that a mechanism computed from parameters in double arithmetic (p[i] - p[j],
// 2 * p[i], 1 / p[i], sin(p[i])) is no marker; one that is huge, tiny or not finite stops the
// generator with an error naming the mechanism. Gravity, masses and inertias are inputs too: the
// layer computes them at run time with the mechanism's own Gravity and Inertias (once per parameter
// vector); the trace only learns from Inertias which masses and inertias are literal zeros.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/multibody/multibody.h"

namespace hybridgait::multibody::codegen {

enum class Op : std::uint8_t {
  kConst, kInput, kAdd, kSub, kMul, kDiv, kNeg, kSin, kCos, kExp, kSqrt, kAtan2
};
// Inputs of the generated functions, by the name of their argument.
enum class Array : std::uint8_t { kQ, kDq, kP, kMass, kInertia, kGravity };
inline const char* ArrayName(Array a) {
  switch (a) {
    case Array::kQ: return "q";
    case Array::kDq: return "dq";
    case Array::kP: return "p";
    case Array::kMass: return "mass";
    case Array::kInertia: return "inertia";
    case Array::kGravity: return "gravity";
  }
  return "?";
}

struct Node {
  Op op;
  Array array;  // kInput
  int a, b;     // operands (-1: none); kInput: a is the index
  double value; // kConst
};

// The expression graph of one trace.
class Graph {
 public:
  static Graph& Current() {
    static Graph g;
    return g;
  }
  void Clear() {
    nodes_.clear();
    index_.clear();
  }
  const Node& node(int id) const { return nodes_[static_cast<size_t>(id)]; }
  int size() const { return static_cast<int>(nodes_.size()); }

  int Constant(double v) {
    if (v == 0) v = 0.0;  // -0 and 0 are one node (only exact identities are folded)
    return Intern({Op::kConst, Array::kQ, -1, -1, v});
  }
  int Input(Array array, int index) { return Intern({Op::kInput, array, index, -1, 0.0}); }
  bool IsConst(int id, double* v = nullptr) const {
    if (node(id).op != Op::kConst) return false;
    if (v) *v = node(id).value;
    return true;
  }
  bool IsConst(int id, double v) const { return node(id).op == Op::kConst && node(id).value == v; }

  int Unary(Op op, int a) {
    double va;
    if (IsConst(a, &va)) {
      switch (op) {
        case Op::kNeg: return Constant(-va);
        case Op::kSin: return Constant(std::sin(va));
        case Op::kCos: return Constant(std::cos(va));
        case Op::kExp: return Constant(std::exp(va));
        case Op::kSqrt: return Constant(std::sqrt(va));
        default: break;
      }
    }
    if (op == Op::kNeg && node(a).op == Op::kNeg) return node(a).a;  // -(-x) = x
    return Intern({op, Array::kQ, a, -1, 0.0});
  }

  int Binary(Op op, int a, int b) {
    double va = 0, vb = 0;
    const bool ca = IsConst(a, &va), cb = IsConst(b, &vb);
    if (ca && cb) {
      switch (op) {
        case Op::kAdd: return Constant(va + vb);
        case Op::kSub: return Constant(va - vb);
        case Op::kMul: return Constant(va * vb);
        case Op::kDiv: return Constant(va / vb);
        case Op::kAtan2: return Constant(std::atan2(va, vb));
        default: break;
      }
    }
    switch (op) {
      case Op::kAdd:
        if (ca && va == 0) return b;
        if (cb && vb == 0) return a;
        if (node(b).op == Op::kNeg) return Binary(Op::kSub, a, node(b).a);  // a + (-b) = a - b
        if (node(a).op == Op::kNeg) return Binary(Op::kSub, b, node(a).a);  // (-a) + b = b - a
        if (b < a) std::swap(a, b);
        break;
      case Op::kSub:
        if (cb && vb == 0) return a;
        if (ca && va == 0) return Unary(Op::kNeg, b);
        if (a == b) return Constant(0.0);
        if (node(b).op == Op::kNeg) return Binary(Op::kAdd, a, node(b).a);  // a - (-b) = a + b
        break;
      case Op::kMul:
        if ((ca && va == 0) || (cb && vb == 0)) return Constant(0.0);
        if (ca && va == 1) return b;
        if (cb && vb == 1) return a;
        if (ca && va == -1) return Unary(Op::kNeg, b);
        if (cb && vb == -1) return Unary(Op::kNeg, a);
        // Negations outside products, so that -(x y) and (-x) y are one node.
        if (node(a).op == Op::kNeg) return Unary(Op::kNeg, Binary(Op::kMul, node(a).a, b));
        if (node(b).op == Op::kNeg) return Unary(Op::kNeg, Binary(Op::kMul, a, node(b).a));
        if (b < a) std::swap(a, b);
        break;
      case Op::kDiv:
        if (cb && vb == 1) return a;
        if (ca && va == 0) return Constant(0.0);
        break;
      default:
        break;
    }
    return Intern({op, Array::kQ, a, b, 0.0});
  }

 private:
  struct Key {
    std::uint64_t bits;
    int a, b;
    std::uint8_t op, array;
    bool operator==(const Key& o) const {
      return bits == o.bits && a == o.a && b == o.b && op == o.op && array == o.array;
    }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      std::uint64_t h = k.bits * 0x9E3779B97F4A7C15ull;
      h ^= (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.a)) << 32) ^
           static_cast<std::uint32_t>(k.b);
      h ^= (static_cast<std::uint64_t>(k.op) << 8 | k.array) * 0xC2B2AE3D27D4EB4Full;
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };
  int Intern(const Node& n) {
    Key k{0, n.a, n.b, static_cast<std::uint8_t>(n.op), static_cast<std::uint8_t>(n.array)};
    std::memcpy(&k.bits, &n.value, sizeof(double));
    const auto it = index_.find(k);
    if (it != index_.end()) return it->second;
    const int id = size();
    nodes_.push_back(n);
    index_.emplace(k, id);
    return id;
  }
  std::vector<Node> nodes_;
  std::unordered_map<Key, int, KeyHash> index_;
};

// The parameter markers (see the file comment).
inline double ParameterMarker(int i) { return std::ldexp(1.0 + (i + 1) / 128.0, 1000); }
// What mechanism is being traced, for the error messages.
inline std::string& TracedMechanism() {
  static std::string name;
  return name;
}
// A new trace of the mechanism `name` with `num_parameters` parameters: the graph cleared, and the
// parameter vector the mechanism's functions are given (its markers, which the graph turns into
// parameter inputs).
inline std::vector<double> StartTrace(const std::string& name, int num_parameters) {
  TracedMechanism() = name;
  std::vector<double> markers(static_cast<size_t>(num_parameters));
  for (int i = 0; i < num_parameters; ++i) markers[static_cast<size_t>(i)] = ParameterMarker(i);
  Graph::Current().Clear();
  return markers;
}

// A double entering the graph: a constant, or a parameter (possibly negated) if it is a marker.
inline int FromDouble(double x) {
  Graph& g = Graph::Current();
  const double m = std::fabs(x);
  if (!std::isfinite(x) || m >= 0x1p900 || (m != 0 && m <= 0x1p-900)) {
    for (int i = 0; i < 127; ++i) {
      if (m == ParameterMarker(i)) {
        const int in = g.Input(Array::kP, i);
        return x < 0 ? g.Unary(Op::kNeg, in) : in;
      }
    }
    std::ostringstream s;
    s << "mechanism " << TracedMechanism() << " computes with a parameter in double arithmetic "
      << "(value " << x << " met in its kinematics); combine parameters with the kinematics' "
      << "scalar only (p[i] * s, s - p[i]), e.g. p[i] * e - p[j] * e instead of (p[i] - p[j]) * e";
    throw std::runtime_error(s.str());
  }
  return g.Constant(x);
}

// The tracing scalar: a node of the current graph.
struct Sym {
  int id;
  Sym() : id(Graph::Current().Constant(0.0)) {}
  Sym(double x) : id(FromDouble(x)) {}  // NOLINT(google-explicit-constructor)
  static Sym Node(int i) {
    Sym s;
    s.id = i;
    return s;
  }
  static Sym Input(Array a, int i) { return Node(Graph::Current().Input(a, i)); }
  Sym& operator+=(const Sym& o) { return *this = Node(Graph::Current().Binary(Op::kAdd, id, o.id)); }
  Sym& operator-=(const Sym& o) { return *this = Node(Graph::Current().Binary(Op::kSub, id, o.id)); }
  Sym& operator*=(const Sym& o) { return *this = Node(Graph::Current().Binary(Op::kMul, id, o.id)); }
  Sym& operator/=(const Sym& o) { return *this = Node(Graph::Current().Binary(Op::kDiv, id, o.id)); }
};
inline Sym operator+(const Sym& a, const Sym& b) { return Sym::Node(Graph::Current().Binary(Op::kAdd, a.id, b.id)); }
inline Sym operator-(const Sym& a, const Sym& b) { return Sym::Node(Graph::Current().Binary(Op::kSub, a.id, b.id)); }
inline Sym operator*(const Sym& a, const Sym& b) { return Sym::Node(Graph::Current().Binary(Op::kMul, a.id, b.id)); }
inline Sym operator/(const Sym& a, const Sym& b) { return Sym::Node(Graph::Current().Binary(Op::kDiv, a.id, b.id)); }
inline Sym operator+(const Sym& a, double b) { return a + Sym(b); }
inline Sym operator-(const Sym& a, double b) { return a - Sym(b); }
inline Sym operator*(const Sym& a, double b) { return a * Sym(b); }
inline Sym operator/(const Sym& a, double b) { return a / Sym(b); }
inline Sym operator+(double a, const Sym& b) { return Sym(a) + b; }
inline Sym operator-(double a, const Sym& b) { return Sym(a) - b; }
inline Sym operator*(double a, const Sym& b) { return Sym(a) * b; }
inline Sym operator/(double a, const Sym& b) { return Sym(a) / b; }
inline Sym operator-(const Sym& a) { return Sym::Node(Graph::Current().Unary(Op::kNeg, a.id)); }
inline Sym operator+(const Sym& a) { return a; }
inline Sym sin(const Sym& a) { return Sym::Node(Graph::Current().Unary(Op::kSin, a.id)); }
inline Sym cos(const Sym& a) { return Sym::Node(Graph::Current().Unary(Op::kCos, a.id)); }
inline Sym exp(const Sym& a) { return Sym::Node(Graph::Current().Unary(Op::kExp, a.id)); }
inline Sym sqrt(const Sym& a) { return Sym::Node(Graph::Current().Unary(Op::kSqrt, a.id)); }
inline Sym atan2(const Sym& y, const Sym& x) {
  return Sym::Node(Graph::Current().Binary(Op::kAtan2, y.id, x.id));
}
// A mass or inertia the trace knows to be a literal zero (Multibody's assembly skips its terms).
inline bool IsZeroCoefficient(const Sym& s) { return Graph::Current().IsConst(s.id, 0.0); }
// Branching on a traced value would freeze one branch into the generated code.
inline double ScalarValue(const Sym&) {
  throw std::runtime_error("mechanism " + TracedMechanism() +
                           " branches on a scalar (ScalarValue) in its kinematics; the generated "
                           "code cannot follow a branch");
}

}  // namespace hybridgait::multibody::codegen

namespace Eigen {
template <>
struct NumTraits<hybridgait::multibody::codegen::Sym> {
  typedef hybridgait::multibody::codegen::Sym Real;
  typedef hybridgait::multibody::codegen::Sym NonInteger;
  typedef hybridgait::multibody::codegen::Sym Nested;
  typedef hybridgait::multibody::codegen::Sym Literal;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline int digits10() { return 15; }
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<hybridgait::multibody::codegen::Sym, double, BinaryOp> {
  typedef hybridgait::multibody::codegen::Sym ReturnType;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, hybridgait::multibody::codegen::Sym, BinaryOp> {
  typedef hybridgait::multibody::codegen::Sym ReturnType;
};
}  // namespace Eigen

namespace hybridgait::multibody::codegen {

// Straight-line C++ for the given outputs: `const double tN = ...;` for every live node, then
// `target = value;` per output.
class Emitter {
 public:
  void Output(const std::string& target, const Sym& s) { outputs_.push_back({target, s.id}); }
  // Number of arithmetic operations written (for the generator's summary).
  int operations() const { return operations_; }

  void Write(std::ostream& os) {
    const Graph& g = Graph::Current();
    std::vector<char> live(static_cast<size_t>(g.size()), 0);
    std::vector<int> stack;
    for (const auto& o : outputs_) stack.push_back(o.second);
    while (!stack.empty()) {
      const int id = stack.back();
      stack.pop_back();
      if (live[static_cast<size_t>(id)]) continue;
      live[static_cast<size_t>(id)] = 1;
      const Node& n = g.node(id);
      if (n.op == Op::kConst || n.op == Op::kInput) continue;
      stack.push_back(n.a);
      if (n.b >= 0) stack.push_back(n.b);
    }
    operations_ = 0;
    for (int id = 0; id < g.size(); ++id) {  // ids are in topological order
      const Node& n = g.node(id);
      if (!live[static_cast<size_t>(id)] || n.op == Op::kConst || n.op == Op::kInput) continue;
      ++operations_;
      os << "  const double t" << id << " = ";
      const std::string a = Ref(n.a), b = n.b >= 0 ? Ref(n.b) : std::string();
      switch (n.op) {
        case Op::kAdd: os << a << " + " << b; break;
        case Op::kSub: os << a << " - " << b; break;
        case Op::kMul: os << a << " * " << b; break;
        case Op::kDiv: os << a << " / " << b; break;
        case Op::kNeg: os << "-" << a; break;
        case Op::kSin: os << "std::sin(" << a << ")"; break;
        case Op::kCos: os << "std::cos(" << a << ")"; break;
        case Op::kExp: os << "std::exp(" << a << ")"; break;
        case Op::kSqrt: os << "std::sqrt(" << a << ")"; break;
        case Op::kAtan2: os << "std::atan2(" << a << ", " << b << ")"; break;
        default: break;
      }
      os << ";\n";
    }
    for (const auto& o : outputs_) os << "  " << o.first << " = " << Ref(o.second) << ";\n";
  }

 private:
  static std::string Ref(int id) {
    const Node& n = Graph::Current().node(id);
    if (n.op == Op::kConst) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%a", n.value);  // exact (hexadecimal floating literal)
      return n.value < 0 ? "(" + std::string(buf) + ")" : std::string(buf);
    }
    if (n.op == Op::kInput) return std::string(ArrayName(n.array)) + "[" + std::to_string(n.a) + "]";
    return "t" + std::to_string(id);
  }
  std::vector<std::pair<std::string, int>> outputs_;
  int operations_ = 0;
};

// One trace of mechanism K, into the cleared graph: the mechanism's own kinematics evaluated with
// Taylor2<Sym, NQ> seeded with symbolic q and dq (and with the parameter markers), and the layer's
// own assembly of M and h (Multibody<K>::AssembleMassAndBias) and, with_contacts, of the contact
// kinematics (AssembleContacts). Masses and inertias are runtime inputs, except the literal zeros
// of the mechanism's Inertias; gravity is an input. The trace of both generators: the double
// path's (GenerateDynamics, below) and the Jet path's (derivatives.h).
template <class K>
struct MechanismTrace {
  typename Multibody<K>::template MatrixQ<Sym> M;
  typename Multibody<K>::template VectorQ<Sym> h;
  typename Multibody<K>::template ContactKinematics<Sym> contacts;  // with_contacts only
};
template <class K>
void TraceMechanism(const std::string& name, bool with_contacts, MechanismTrace<K>* trace) {
  using MB = Multibody<K>;
  constexpr int kNq = K::kNq, kNb = K::kNb, kNc = K::kNc;
  static_assert(K::kNumParameters > 0,
                "a mechanism with generated dynamics declares kNumParameters (mechanism.h)");
  using S = Taylor2<Sym, kNq>;
  const K k{};
  const std::vector<double> markers = StartTrace(name, K::kNumParameters);
  const double* p = markers.data();
  std::array<S, kNq> qs;
  for (int i = 0; i < kNq; ++i) {
    qs[static_cast<size_t>(i)] =
        S::Coordinate(Sym::Input(Array::kQ, i), Sym::Input(Array::kDq, i), i);
  }
  std::array<Pose<S>, kNb> poses;
  std::array<ContactPoint<S>, (kNc > 0 ? kNc : 1)> cp;
  if constexpr (HasKinematics<K, S>::value && kNc > 0) {
    k.Kinematics(qs.data(), p, poses.data(), with_contacts ? cp.data() : nullptr);
  } else {
    k.Bodies(qs.data(), p, poses.data());
    if constexpr (kNc > 0) {
      if (with_contacts) k.Contacts(qs.data(), p, cp.data());
    }
  }
  std::array<BodyInertia, kNb> traced;
  k.Inertias(p, traced.data());
  std::array<Sym, kNb> mass, inertia;
  for (int b = 0; b < kNb; ++b) {
    const size_t u = static_cast<size_t>(b);
    mass[u] = traced[u].mass == 0 ? Sym(0.0) : Sym::Input(Array::kMass, b);
    inertia[u] = traced[u].inertia == 0 ? Sym(0.0) : Sym::Input(Array::kInertia, b);
  }
  const Sym gravity[2] = {Sym::Input(Array::kGravity, 0), Sym::Input(Array::kGravity, 1)};
  MB::template AssembleMassAndBias<Sym, Sym>(poses.data(), mass.data(), inertia.data(), gravity,
                                             &trace->M, &trace->h);
  if constexpr (kNc > 0) {
    if (with_contacts) {
      std::array<Sym, kNc> radius;
      for (int c = 0; c < kNc; ++c) {
        radius[static_cast<size_t>(c)] = Sym(cp[static_cast<size_t>(c)].radius);
      }
      MB::template AssembleContacts<Sym, Sym>(cp.data(), radius.data(), &trace->contacts);
    }
  }
}

// The definitions of GeneratedDynamics<K>::Evaluate, EvaluateWithContacts and ContactHeights for
// mechanism K, whose C++ name (as written in the generated file's namespace hybridgait::multibody)
// is `name`. Writes a one-line summary (operations per function) to `log`.
template <class K>
void GenerateDynamics(const std::string& name, std::ostream& out, std::ostream& log) {
  constexpr int kNq = K::kNq, kNc = K::kNc;
  using S = Taylor2<Sym, kNq>;

  for (const bool with_contacts : {false, true}) {
    if (with_contacts && kNc == 0) break;
    MechanismTrace<K> trace;
    TraceMechanism<K>(name, with_contacts, &trace);
    const auto& M = trace.M;
    const auto& h = trace.h;
    Emitter e;
    for (int c = 0; c < kNq; ++c) {
      for (int r = 0; r < kNq; ++r) e.Output("M[" + std::to_string(r + kNq * c) + "]", M(r, c));
    }
    for (int r = 0; r < kNq; ++r) e.Output("h[" + std::to_string(r) + "]", h[r]);
    if constexpr (kNc > 0) {
      if (with_contacts) {
        const auto& ck = trace.contacts;
        for (int c = 0; c < kNc; ++c) {
          const size_t u = static_cast<size_t>(c);
          for (int i = 0; i < 2; ++i) {
            e.Output("position[" + std::to_string(2 * c + i) + "]", ck.position[u][i]);
            e.Output("bias[" + std::to_string(2 * c + i) + "]", ck.bias[u][i]);
            for (int j = 0; j < kNq; ++j) {
              e.Output("jacobian[" + std::to_string(2 * kNq * c + i + 2 * j) + "]",
                       ck.jacobian[u](i, j));
            }
          }
        }
      }
    }
    out << "void GeneratedDynamics<" << name << ">::"
        << (with_contacts ? "EvaluateWithContacts" : "Evaluate")
        << "(const double* q, const double* dq, const double* p, const double* mass,\n"
        << "    const double* inertia, const double* gravity, double* M, double* h"
        << (with_contacts ? ", double* position,\n    double* jacobian, double* bias" : "")
        << ") {\n"
        << "  (void)q; (void)dq; (void)p; (void)mass; (void)inertia; (void)gravity;\n";
    e.Write(out);
    out << "}\n\n";
    log << name << (with_contacts ? " with contacts" : "") << ": " << e.operations()
        << " operations (graph of " << Graph::Current().size() << " nodes)\n";
  }

  // ContactHeights: the y coordinate of every contact point, centre - radius, from the
  // mechanism's Contacts as Multibody::ContactPosition evaluates them (the value parts of Taylor2
  // are the plain evaluation's operations; the derivative parts are dead and not written).
  const K k{};
  const std::vector<double> markers = StartTrace(name, K::kNumParameters);
  const double* p = markers.data();
  Emitter e;
  if constexpr (kNc > 0) {
    std::array<S, kNq> qs;
    for (int i = 0; i < kNq; ++i) {
      qs[static_cast<size_t>(i)] = S::Coordinate(Sym::Input(Array::kQ, i), Sym(0.0), i);
    }
    std::array<ContactPoint<S>, kNc> cp;
    k.Contacts(qs.data(), p, cp.data());
    for (int c = 0; c < kNc; ++c) {
      const size_t u = static_cast<size_t>(c);
      e.Output("height[" + std::to_string(c) + "]", cp[u].centre[1].a - Sym(cp[u].radius));
    }
  }
  out << "void GeneratedDynamics<" << name
      << ">::ContactHeights(const double* q, const double* p, double* height) {\n"
      << "  (void)q; (void)p; (void)height;\n";
  e.Write(out);
  out << "}\n\n";
  log << name << " contact heights: " << e.operations() << " operations\n";
}

}  // namespace hybridgait::multibody::codegen

