// Build-time code generation for the multibody layer's Jet path (exact Jacobians of the flows).
//
// GenerateJetDynamics<K>() traces M, h and the contact kinematics of mechanism K exactly as
// GenerateDynamics<K>() does (trace.h, TraceMechanism: the mechanism's own kinematics with
// Taylor2<Sym, NQ>, the layer's own assembly), then differentiates the traced graph in forward mode with respect to every
// q_i and dq_i: for each input, one pass over the nodes in topological order builds the derivative
// of every node as new nodes of the same hash-consed graph (d(a b) = da b + a db,
// d sin a = cos a da, ...), with the same exact folding, so that structural zeros vanish (M, the
// contact positions and Jacobians do not depend on dq; most nodes depend on a few coordinates
// only) and the derivatives
// share the value's subexpressions (d sin a reuses the value's cos a). It writes the definitions of
// GeneratedDynamics<K>::EvaluateDerivatives and EvaluateWithContactsDerivatives (generated.h):
// the values, as Evaluate and EvaluateWithContacts compute them, and their partial derivatives,
// which the layer combines with the derivative parts of a ceres::Jet q and dq by the chain rule
// (Multibody<K>::DynamicsJet). The double path's functions (trace.h) are not changed by this.
#pragma once

#include <array>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridgait/multibody/codegen/trace.h"

namespace hybridgait::multibody::codegen {

// d node / d input for every node id < n of the current graph (the graph grows by the derivative
// nodes), where the input is (array, index).
inline std::vector<int> ForwardDerivatives(int n, Array array, int index) {
  Graph& g = Graph::Current();
  const int zero = g.Constant(0.0), one = g.Constant(1.0);
  std::vector<int> d(static_cast<size_t>(n), zero);
  auto D = [&](int id) { return d[static_cast<size_t>(id)]; };
  for (int id = 0; id < n; ++id) {
    const Node nd = g.node(id);  // a copy: the graph's storage grows below
    int r = zero;
    switch (nd.op) {
      case Op::kConst:
        break;
      case Op::kInput:
        r = nd.array == array && nd.a == index ? one : zero;
        break;
      case Op::kAdd:
        r = g.Binary(Op::kAdd, D(nd.a), D(nd.b));
        break;
      case Op::kSub:
        r = g.Binary(Op::kSub, D(nd.a), D(nd.b));
        break;
      case Op::kMul:
        r = g.Binary(Op::kAdd, g.Binary(Op::kMul, D(nd.a), nd.b),
                     g.Binary(Op::kMul, nd.a, D(nd.b)));
        break;
      case Op::kDiv:  // d(a / b) = (da - (a / b) db) / b
        if (D(nd.a) != zero || D(nd.b) != zero) {
          r = g.Binary(Op::kDiv, g.Binary(Op::kSub, D(nd.a), g.Binary(Op::kMul, id, D(nd.b))),
                       nd.b);
        }
        break;
      case Op::kNeg:
        r = g.Unary(Op::kNeg, D(nd.a));
        break;
      case Op::kSin:
        if (D(nd.a) != zero) r = g.Binary(Op::kMul, g.Unary(Op::kCos, nd.a), D(nd.a));
        break;
      case Op::kCos:
        if (D(nd.a) != zero) {
          r = g.Unary(Op::kNeg, g.Binary(Op::kMul, g.Unary(Op::kSin, nd.a), D(nd.a)));
        }
        break;
      case Op::kExp:
        r = g.Binary(Op::kMul, id, D(nd.a));
        break;
      case Op::kSqrt:  // d sqrt(a) = da / (2 sqrt(a))
        if (D(nd.a) != zero) {
          r = g.Binary(Op::kDiv, D(nd.a), g.Binary(Op::kMul, g.Constant(2.0), id));
        }
        break;
      case Op::kAtan2:  // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        if (D(nd.a) != zero || D(nd.b) != zero) {
          const int num = g.Binary(Op::kSub, g.Binary(Op::kMul, nd.b, D(nd.a)),
                                   g.Binary(Op::kMul, nd.a, D(nd.b)));
          const int den = g.Binary(Op::kAdd, g.Binary(Op::kMul, nd.b, nd.b),
                                   g.Binary(Op::kMul, nd.a, nd.a));
          r = g.Binary(Op::kDiv, num, den);
        }
        break;
    }
    d[static_cast<size_t>(id)] = r;
  }
  return d;
}

// The definitions of GeneratedDynamics<K>::EvaluateDerivatives and
// EvaluateWithContactsDerivatives for mechanism K (see the file comment and generated.h), C++ name
// `name`. Writes a one-line summary per function to `log`.
template <class K>
void GenerateJetDynamics(const std::string& name, std::ostream& out, std::ostream& log) {
  constexpr int kNq = K::kNq, kNc = K::kNc;

  for (const bool with_contacts : {false, true}) {
    if (with_contacts && kNc == 0) break;
    // The trace, as GenerateDynamics' (trace.h).
    MechanismTrace<K> trace;
    TraceMechanism<K>(name, with_contacts, &trace);
    const auto& M = trace.M;
    const auto& h = trace.h;
    // The value outputs (array name, Sym, whether it depends on dq).
    struct Out {
      std::string array;
      int index;
      int id;
      bool rates;  // differentiated with respect to dq as well
    };
    std::vector<Out> outs;
    for (int c = 0; c < kNq; ++c) {
      for (int r = 0; r < kNq; ++r) outs.push_back({"M", r + kNq * c, M(r, c).id, false});
    }
    for (int r = 0; r < kNq; ++r) outs.push_back({"h", r, h[r].id, true});
    if constexpr (kNc > 0) {
      if (with_contacts) {
        const auto& ck = trace.contacts;
        for (int c = 0; c < kNc; ++c) {
          const size_t u = static_cast<size_t>(c);
          for (int i = 0; i < 2; ++i) {
            outs.push_back({"position", 2 * c + i, ck.position[u][i].id, false});
            outs.push_back({"bias", 2 * c + i, ck.bias[u][i].id, true});
            for (int j = 0; j < kNq; ++j) {
              outs.push_back({"jacobian", 2 * kNq * c + i + 2 * j, ck.jacobian[u](i, j).id, false});
            }
          }
        }
      }
    }
    // Sizes of the value arrays (the derivative arrays are column-major n x NQ, or n x 2 NQ for
    // those that depend on dq: column k < NQ is d/dq_k, column NQ + k is d/ddq_k).
    auto size_of = [&](const std::string& a) {
      if (a == "M") return kNq * kNq;
      if (a == "h") return kNq;
      if (a == "jacobian") return 2 * kNq * kNc;
      return 2 * kNc;  // position, bias
    };
    const int n = Graph::Current().size();
    Emitter e;
    for (const Out& o : outs) {
      e.Output(o.array + "[" + std::to_string(o.index) + "]", Sym::Node(o.id));
    }
    for (int k2 = 0; k2 < 2 * kNq; ++k2) {
      const bool rate = k2 >= kNq;
      const std::vector<int> d =
          ForwardDerivatives(n, rate ? Array::kDq : Array::kQ, rate ? k2 - kNq : k2);
      for (const Out& o : outs) {
        if (rate && !o.rates) {
          // M and the contact positions and Jacobians depend on q only (Taylor2's value and
          // gradient parts); the layer's chain rule relies on it.
          if (!Graph::Current().IsConst(d[static_cast<size_t>(o.id)], 0.0)) {
            throw std::runtime_error("mechanism " + name + ": " + o.array +
                                     " depends on dq in the trace; the Jet path assumes not");
          }
          continue;
        }
        e.Output("d" + o.array + "[" + std::to_string(o.index + size_of(o.array) * k2) + "]",
                 Sym::Node(d[static_cast<size_t>(o.id)]));
      }
    }
    out << "void GeneratedDynamics<" << name << ">::"
        << (with_contacts ? "EvaluateWithContactsDerivatives" : "EvaluateDerivatives")
        << "(const double* q, const double* dq, const double* p, const double* mass,\n"
        << "    const double* inertia, const double* gravity, double* M, double* h"
        << (with_contacts ? ", double* position,\n    double* jacobian, double* bias" : "")
        << ", double* dM, double* dh"
        << (with_contacts ? ", double* dposition, double* djacobian, double* dbias" : "")
        << ") {\n"
        << "  (void)q; (void)dq; (void)p; (void)mass; (void)inertia; (void)gravity;\n";
    e.Write(out);
    out << "}\n\n";
    log << name << (with_contacts ? " with contacts" : "") << ", derivatives: " << e.operations()
        << " operations (graph of " << Graph::Current().size() << " nodes)\n";
  }
}

}  // namespace hybridgait::multibody::codegen
