#include "actuated_biped/actuated_biped.h"

#include <cmath>
#include <string>
#include <vector>

namespace hybridgait {

namespace {

using namespace actuated_biped;

// The default state and excitation: a periodic level-ground gait (README.md, "Default gait").
Layout States() {
  return Layout(
      "continuous state",
      {{"gamma", "rad", 0.3003, "stance-leg angle from the vertical (0 = straight up)"},
       {"dgamma", "rad/sqrt(l_0/g)", -0.461, "rate of gamma"},
       {"alpha", "rad", -0.6007, "inter-leg angle, swing relative to stance"},
       {"dalpha", "rad/sqrt(l_0/g)", 0.1629, "rate of alpha"},
       {"time", "sqrt(l_0/g)", 0.0, "excitation clock: time since the last touchdown"},
       {"posWork", "m_0*g*l_0", 0.0, "positive mechanical work of the hip actuator"}});
}

FourierExcitation Excitation() {
  FourierExcitation::Actuator hip{"hip", "m_0*g*l_0", {0.0}, {0.008}, /*has_offset=*/true, 0.012};
  return FourierExcitation({hip}, kHarmonics, kStrideFreq, "strideFreq", 0.5, "sqrt(g/l_0)");
}

Layout Parameters() {
  std::vector<Variable> v = passive_biped::ParameterVariables(/*slope_default=*/0.0);
  for (Variable& e : Excitation().Parameters()) v.push_back(std::move(e));
  return Layout("parameter", std::move(v));
}

std::vector<EventSpec> Events() {
  return {{"touchdown", Direction::kRising, 0,
           "swing-foot height falls through zero with the swing leg in front (alpha > 0); "
           "plastic impact, legs swap, the excitation clock restarts; ends the stride"},
          {"power_hip", Direction::kEither, 0,
           "the hip actuator's power T dalpha changes sign (a kink of the positive-work "
           "integrand); no jump"}};
}

std::vector<OutputSpec> Outputs() {
  using C = OutputSpec::Combine;
  std::vector<OutputSpec> o = WalkerOutputs("l_0", "sqrt(g*l_0)");
  o.push_back({"positive_work", "m_0*g*l_0", "positive mechanical work of the hip actuator",
               C::kSum, "", ""});
  o.push_back({"weight_distance", "m_0*g*l_0",
               "total weight (m1 + 2 m2) g times step_length: the denominator of COT", C::kSum,
               "", ""});
  o.push_back({"COT", "1",
               "cost of transport: positive_work / weight_distance; undefined (NaN) for a gait "
               "that does not move forward",
               C::kRatio, "positive_work", "weight_distance", /*positive_denominator=*/true});
  return o;
}

}  // namespace

ActuatedBiped::ActuatedBiped(ActuatedBipedOptions options)
    : ModelImpl("actuated_biped",
                "the passive biped with a hip torque actuator driven by a Fourier excitation, "
                "walking on level ground",
                States(), Layout("discrete state", {}), Parameters(), Events(),
                {{"gamma", "dgamma", "alpha", "dalpha"},
                 {"gamma", "dgamma", "alpha", "dalpha"},
                 {},
                 "just after touchdown, excitation clock 0 (post-impact states satisfy "
                 "alpha = -2 gamma)",
                 {"time", "posWork"}},
                Outputs()),
      options_(options),
      excitation_(Excitation()) {}

void ActuatedBiped::CheckParameters(const double* p) const {
  HybridModel::CheckParameters(p);
  passive_biped::CheckFootRadius(name(), p);
}

std::optional<double> ActuatedBiped::MechanicalEnergy(const double* y, const double* z,
                                                      const double* p) const {
  return passive_.MechanicalEnergy(y, z, p);
}

void ActuatedBiped::StrideOutputs(const StrideEnds& s, double* values) const {
  using namespace passive_biped;
  values[1] = passive_.StrideLength(s.y_minus, s.z_minus, s.p);                // step_length
  values[3] = s.y_end[actuated_biped::kPosWork] - s.y_start[actuated_biped::kPosWork];
  values[4] = (s.p[kM1] + 2 * s.p[kM2]) * values[1];  // weight_distance (g = 1)
}

std::unique_ptr<HybridModel> MakeActuatedBiped() { return std::make_unique<ActuatedBiped>(); }

}  // namespace hybridgait
