#include "bounding_quadruped/bounding_quadruped.h"

#include <cmath>
#include <limits>

namespace hybridgait {

namespace {

using namespace bounding_quadruped;
constexpr double kInf = std::numeric_limits<double>::infinity();

Layout States() {
  return Layout(
      "continuous state",
      {{"x", "l_0", 0.0, "horizontal position of the main-body CoG"},
       {"dx", "sqrt(g*l_0)", 0.7, "velocity of x"},
       {"y", "l_0", 1.15, "vertical position of the main-body CoG"},
       {"dy", "sqrt(g*l_0)", 0.0, "velocity of y"},
       {"phi", "rad", 0.01, "pitch of the main body (nose up positive)"},
       {"dphi", "rad/sqrt(l_0/g)", 0.15, "rate of phi"},
       {"alphaF", "rad", -0.32, "front-leg angle relative to the main body (0 = straight down)"},
       {"dalphaF", "rad/sqrt(l_0/g)", 0.64, "rate of alphaF"},
       {"lF", "l_0", 1.07, "front-leg length, hip joint to foot centre"},
       {"dlF", "sqrt(g*l_0)", -0.57, "rate of lF"},
       {"alphaB", "rad", 0.01, "back-leg angle relative to the main body (0 = straight down)"},
       {"dalphaB", "rad/sqrt(l_0/g)", 0.89, "rate of alphaB"},
       {"lB", "l_0", 0.97, "back-leg length, hip joint to foot centre"},
       {"dlB", "sqrt(g*l_0)", 0.10, "rate of lB"},
       {"time", "sqrt(l_0/g)", 0.0, "excitation clock: time since the start of the stride"},
       {"posWork", "m_0*g*l_0", 0.0, "positive mechanical work of the actuators"}});
}

Layout DiscreteStates() {
  return Layout("discrete state",
                {Bounded({"phaseF", "1", kFlight, "front leg: 1 stance, 2 flight"}, 1, 2),
                 Bounded({"phaseB", "1", kFlight, "back leg: 1 stance, 2 flight"}, 1, 2),
                 {"COT", "1", 0.0, "cost of transport posWork / x, set at the stride end"}});
}

std::vector<FourierExcitation::Actuator> Actuators() {
  return {{"alphaF", "rad", {0.12, 0.02}, {-0.27, -0.03}},
          {"lF", "l_0", {-0.03, -0.03}, {0.05, 0.02}},
          {"alphaB", "rad", {0.19, 0.04}, {0.10, -0.02}},
          {"lB", "l_0", {-0.03, 0.01}, {-0.01, -0.02}}};
}

FourierExcitation Excitation() {
  return FourierExcitation(Actuators(), kHarmonics, kStrideFreq, "strideFreq", 0.5,
                           "sqrt(g/l_0)");
}

Layout Parameters() {
  const auto pos = [](Variable v) { return Bounded(std::move(v), 0, kInf, true); };
  const auto nonneg = [](Variable v) { return Bounded(std::move(v), 0, kInf); };
  std::vector<Variable> v = {
      pos({"g", "g", 1.0, "gravity"}),
      pos({"l_0", "l_0", 1.0, "rest leg length"}),
      {"alphaF_0", "rad", 0.0, "resting angle of the front leg"},
      {"alphaB_0", "rad", 0.0, "resting angle of the back leg"},
      pos({"m1", "m_0", 0.70, "mass of the main body"}),
      nonneg({"m2", "m_0", 0.10, "mass of each upper leg segment"}),
      pos({"m3", "m_0", 0.05, "mass of each lower leg segment"}),
      nonneg({"l1", "l_0", 0.75, "main-body CoG to each hip joint"}),
      {"l2", "l_0", 0.25, "hip joint to the CoG of the upper leg segment"},
      {"l3", "l_0", 0.25, "foot centre to the CoG of the lower leg segment"},
      nonneg({"rFoot", "l_0", 0.05, "foot radius"}),
      pos({"j1", "m_0*l_0^2", 0.4, "inertia of the main body about its CoG"}),
      nonneg({"j2", "m_0*l_0^2", 0.002, "inertia of an upper leg segment about its CoG"}),
      nonneg({"j3", "m_0*l_0^2", 0.002, "inertia of a lower leg segment about its CoG"}),
      nonneg({"kalpha", "m_0*g*l_0/rad", 5.0, "rotational spring stiffness of the hip joints"}),
      nonneg({"balphaRat", "1", 0.2, "damping ratio of the hip springs"}),
      nonneg({"kl", "m_0*g/l_0", 10.0, "linear spring stiffness of the leg joints"}),
      nonneg({"blRat", "1", 0.2, "damping ratio of the leg springs"}),
      Bounded({"slope", "rad", 0.0,
               "ground inclination, positive downhill (extension: gravity rotated; 0 is Remy's "
               "model)"},
              -M_PI / 2, M_PI / 2, true, true),
  };
  for (Variable& e : Excitation().Parameters()) v.push_back(std::move(e));
  return Layout("parameter", std::move(v));
}

std::vector<EventSpec> Events() {
  std::vector<EventSpec> e = {
      {"front_touchdown", Direction::kRising, 0,
       "front foot reaches the ground (-height rises through 0) in flight; plastic impact"},
      {"front_liftoff", Direction::kRising, 0,
       "front foot in stance: its normal force falls below -0.1 m_0 g; the contact opens"},
      {"back_touchdown", Direction::kRising, 0,
       "back foot reaches the ground in flight; plastic impact"},
      {"back_liftoff", Direction::kRising, 0,
       "back foot in stance: its normal force falls below -0.1 m_0 g; the contact opens"},
      {"stride_end", Direction::kRising, 0,
       "one excitation period has passed with both legs in the air; the clock goes back one "
       "period and COT is set; ends the stride"},
  };
  for (const char* a : {"alphaF", "lF", "alphaB", "lB"}) {
    e.push_back({std::string("power_") + a, Direction::kEither, 0,
                 std::string("the power of actuator ") + a +
                     " changes sign (a kink of the positive-work integrand); no jump"});
  }
  return e;
}

SectionSpec Section() {
  const std::vector<std::string> s = {"dx",      "y",      "dy",      "phi", "dphi",
                                      "alphaF",  "dalphaF", "lF",     "dlF", "alphaB",
                                      "dalphaB", "lB",     "dlB"};
  return {s, s, {}, "just after the stride end: both legs in flight, excitation phase 0",
          {"x", "time", "posWork"}};
}

std::vector<OutputSpec> Outputs() {
  using C = OutputSpec::Combine;
  return {{"step_length", "l_0", "forward distance of the main body in the stride", C::kSum, "", ""},
          {"speed", "sqrt(g*l_0)", "step_length / stride_time", C::kRatio, "step_length",
           "stride_time"},
          {"positive_work", "m_0*g*l_0", "positive mechanical work of the actuators", C::kSum, "",
           ""},
          {"COT", "1",
           "cost of transport: positive_work / step_length (m_0 = g = 1); undefined (NaN) for "
           "a gait that does not move forward",
           C::kRatio, "positive_work", "step_length", /*positive_denominator=*/true}};
}

}  // namespace

BoundingQuadruped::BoundingQuadruped(BoundingQuadrupedOptions options)
    : ModelImpl("bounding_quadruped",
                "Remy's planar bounding quadruped: main body, two legs with series-elastic hip and "
                "leg actuators driven by a Fourier excitation, disc feet",
                States(), DiscreteStates(), Parameters(), Events(), Section(), Outputs()),
      options_(options),
      excitation_(Excitation()) {}

BoundingQuadruped::Energies BoundingQuadruped::EnergiesAt(const double* y, const double* p) const {
  FlowTerms<double> f;
  for (int i = 0; i < 7; ++i) {
    f.q[i] = y[kQ[i]];
    f.dq[i] = y[kDQ[i]];
  }
  MotorStates(y[kTime], p, f.u.data());
  Energies e;
  e.kinetic = body_.KineticEnergy(f.q.data(), f.dq.data(), p);
  e.gravity = body_.PotentialEnergy(f.q.data(), p);
  const double da_f = p[kAlphaF0] + f.u[0] - f.q[3], dl_f = p[kL0] + f.u[2] - f.q[4];
  const double da_b = p[kAlphaB0] + f.u[4] - f.q[5], dl_b = p[kL0] + f.u[6] - f.q[6];
  e.spring = 0.5 * p[kKAlpha] * (da_f * da_f + da_b * da_b) + 0.5 * p[kKL] * (dl_f * dl_f + dl_b * dl_b);
  return e;
}

std::optional<double> BoundingQuadruped::MechanicalEnergy(const double* y, const double* /*z*/,
                                                          const double* p) const {
  const Energies e = EnergiesAt(y, p);
  return e.kinetic + e.gravity + e.spring;
}

void BoundingQuadruped::StrideOutputs(const StrideEnds& s, double* values) const {
  values[1] = s.y_end[kX] - s.y_start[kX];              // step_length
  values[3] = s.y_end[kPosWork] - s.y_start[kPosWork];  // positive_work
}

std::unique_ptr<HybridModel> MakeBoundingQuadruped() { return std::make_unique<BoundingQuadruped>(); }

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(bounding_quadruped::Mechanism, double);
HYBRIDGAIT_INSTANTIATE_MULTIBODY_CONSTRAINED_DYNAMICS(bounding_quadruped::Mechanism, double);

}  // namespace hybridgait
