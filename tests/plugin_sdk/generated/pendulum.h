// A pendulum (mass 2 at distance l = p[0] from its pivot, inertia 0.1 about its centre) with a
// point at the bob as its contact: a mechanism whose dynamics the build generates.
#pragma once

#include "hybridgait/multibody/generated.h"
#include "hybridgait/multibody/multibody.h"

namespace sdk_test {

struct Pendulum : hybridgait::multibody::Mechanism<1, 1, 1> {
  static constexpr int kNumParameters = 1;
  void Inertias(const double*, hybridgait::multibody::BodyInertia* b) const { b[0] = {2.0, 0.1}; }
  Eigen::Vector2d Gravity(const double*) const { return {0.0, -9.81}; }
  template <typename S>
  void Bodies(const S* q, const double* p, hybridgait::multibody::Pose<S>* b) const {
    b[0].position = p[0] * hybridgait::multibody::DownAxis(q[0]);
    b[0].angle = q[0];
  }
  template <typename S>
  void Contacts(const S* q, const double* p, hybridgait::multibody::ContactPoint<S>* c) const {
    c[0].centre = p[0] * hybridgait::multibody::DownAxis(q[0]);
    c[0].angle = q[0];
    c[0].radius = 0.0;
  }
};

}  // namespace sdk_test

HYBRIDGAIT_MULTIBODY_GENERATED(sdk_test::Pendulum);
