// The model-file fuzz loop shared by the reader's and the joint tree's tests: mutated copies of a
// valid file (fragments inserted, text erased or replaced) each load or fail with one
// InvalidArgument line "bad.toml:LINE: key '...'"; a model that loads evaluates its flow, its flow
// Jacobian, its guards and every jump Jacobian at its defaults without crashing.
#pragma once

#include <algorithm>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait::modelfile {

// `cases` mutations of `base` (1 to 3 edits each, at offsets from `mutate_from` on) with a
// generator seeded by `seed`; *loaded counts the ones that still loaded.
inline void FuzzModelFile(const std::string& base, const std::vector<std::string>& fragments,
                          size_t mutate_from, int cases, unsigned seed, int* loaded) {
  std::mt19937 rng(seed);
  const auto pick = [&](size_t lo, size_t hi) {
    return std::uniform_int_distribution<size_t>(lo, hi)(rng);
  };
  *loaded = 0;
  for (int n = 0; n < cases; ++n) {
    std::string text = base;
    const int mutations = std::uniform_int_distribution<int>(1, 3)(rng);
    for (int k = 0; k < mutations; ++k) {
      const size_t at = pick(std::min(mutate_from, text.size()), text.size());
      const size_t len = pick(0, 8);
      const std::string& f = fragments[pick(0, fragments.size() - 1)];
      switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: text.insert(at, f); break;
        case 1: text.erase(at, len); break;
        default: text.replace(at, std::min(len, text.size() - at), f); break;
      }
    }
    try {
      const auto m = ParseModelFile(text, "bad.toml");
      ++*loaded;
      const Eigen::VectorXd y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
                            p = m->DefaultParameters();
      Eigen::VectorXd f(m->ny()), jac(m->ny() * m->ny()), g(m->ne());
      m->FlowMap(0, y.data(), z.data(), p.data(), f.data());
      m->FlowJacobian(0, y.data(), z.data(), p.data(), f.data(), jac.data());
      m->EventFunctions(0, y.data(), z.data(), p.data(), g.data());
      for (int e = 0; e < m->ne(); ++e) {
        Eigen::VectorXd yp(m->ny()), zp = z;
        m->JumpJacobian(e, 0, y.data(), z.data(), p.data(), yp.data(), zp.data(), jac.data());
      }
    } catch (const InvalidArgument& e) {
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind("bad.toml:", 0), 0u) << msg << "\n--- file:\n" << text;
      ASSERT_NE(msg.find(": key '"), std::string::npos) << msg << "\n--- file:\n" << text;
      ASSERT_EQ(msg.find('\n'), std::string::npos) << msg << "\n--- file:\n" << text;
    } catch (const std::exception& e) {
      FAIL() << "not an InvalidArgument: " << e.what() << "\n--- file:\n" << text;
    }
  }
}

}  // namespace hybridgait::modelfile
