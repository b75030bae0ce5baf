#include "fourier_nodes.h"

#include <algorithm>
#include <cmath>

namespace hybridgait::modelfile_internal {

FourierNodes MakeFourierNodes(modelfile::Graph* graph, int clock, int frequency,
                              const std::vector<FourierActuatorNodes>& actuators) {
  modelfile::Graph& g = *graph;
  const int w = g.Mul(g.Constant(2 * M_PI), frequency);
  const int phi = g.Mul(w, clock);
  const int s1 = g.Make(modelfile::Op::kSin, phi), c1 = g.Make(modelfile::Op::kCos, phi);
  FourierNodes out;
  for (const FourierActuatorNodes& a : actuators) {
    out.u.push_back(a.offset >= 0 ? a.offset : g.Constant(0));
    out.du.push_back(g.Constant(0));
  }
  size_t harmonics = 0;
  for (const FourierActuatorNodes& a : actuators) harmonics = std::max(harmonics, a.sin_k.size());
  int sk = s1, ck = c1;  // sin(k phi), cos(k phi)
  for (size_t k = 1; k <= harmonics; ++k) {
    const int kw = g.Mul(g.Constant(static_cast<double>(k)), w);
    for (size_t i = 0; i < actuators.size(); ++i) {
      const FourierActuatorNodes& a = actuators[i];
      if (k > a.sin_k.size()) continue;
      const int sa = a.sin_k[k - 1], ca = a.cos_k[k - 1];
      out.u[i] = g.Add(out.u[i], g.Add(g.Mul(sa, sk), g.Mul(ca, ck)));
      out.du[i] = g.Add(out.du[i], g.Mul(kw, g.Sub(g.Mul(sa, ck), g.Mul(ca, sk))));
    }
    if (k == harmonics) break;
    const int s_next = g.Add(g.Mul(sk, c1), g.Mul(ck, s1));
    const int c_next = g.Sub(g.Mul(ck, c1), g.Mul(sk, s1));
    sk = s_next;
    ck = c_next;
  }
  return out;
}

}  // namespace hybridgait::modelfile_internal
