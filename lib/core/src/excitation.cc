#include "hybridgait/core/excitation.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

// The last coefficient vector each thread asked ActiveHarmonics about, and the answer. Excitations
// with more coefficients than the key holds are not cached (they are counted on every call).
struct ActiveHarmonicsCache {
  std::uint64_t id = 0;  // 0: empty (ids start at 1)
  int n = 0;
  int active = 0;
  double key[512];
};
thread_local ActiveHarmonicsCache active_harmonics_cache;
std::atomic<std::uint64_t> next_excitation_id{1};

}  // namespace

FourierExcitation::FourierExcitation(std::vector<Actuator> actuators, int harmonics,
                                     int first_parameter, std::string frequency_name,
                                     double frequency_default, std::string frequency_unit)
    : actuators_(std::move(actuators)),
      harmonics_(harmonics),
      first_(first_parameter),
      frequency_name_(std::move(frequency_name)),
      frequency_default_(frequency_default),
      frequency_unit_(std::move(frequency_unit)),
      id_(next_excitation_id.fetch_add(1, std::memory_order_relaxed)) {
  Require(harmonics_ >= 1 && harmonics_ <= 100,
          "FourierExcitation: harmonics = " + std::to_string(harmonics_) +
              " is out of range; give 1..100 harmonics");
  Require(first_ >= 0, "FourierExcitation: first_parameter must be >= 0");
  Require(!actuators_.empty(), "FourierExcitation: declare at least one actuator");
  int index = first_ + 1;
  for (const Actuator& a : actuators_) {
    Require(!a.name.empty(), "FourierExcitation: an actuator has no name");
    Require(static_cast<int>(a.sin_defaults.size()) <= harmonics_ &&
                static_cast<int>(a.cos_defaults.size()) <= harmonics_,
            "FourierExcitation: actuator " + a.name + " has more default coefficients than the " +
                std::to_string(harmonics_) + " harmonics");
    offset_index_.push_back(a.has_offset ? index++ : -1);
    sin_index_.push_back(index);
    index += 2 * harmonics_;
  }
}

int FourierExcitation::ActiveHarmonics(const double* p) const {
  // The coefficients follow the frequency parameter; the offsets among them change no answer,
  // but keeping them in the key keeps it one contiguous block.
  const double* const coefficients = p + first_ + 1;
  const int n = sin_index_.back() + 2 * harmonics_ - (first_ + 1);
  ActiveHarmonicsCache& cache = active_harmonics_cache;
  const bool cacheable = n <= static_cast<int>(std::size(cache.key));
  const size_t bytes = sizeof(double) * static_cast<size_t>(n);
  if (cacheable && cache.id == id_ && cache.n == n &&
      std::memcmp(cache.key, coefficients, bytes) == 0) {
    return cache.active;
  }
  int active = 0;
  for (const int base : sin_index_) {
    for (int k = active + 1; k <= harmonics_; ++k) {
      if (p[base + k - 1] != 0 || p[base + harmonics_ + k - 1] != 0) active = k;
    }
  }
  if (cacheable) {
    cache.id = id_;
    cache.n = n;
    cache.active = active;
    std::memcpy(cache.key, coefficients, bytes);
  }
  return active;
}

std::vector<Variable> FourierExcitation::Parameters() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<Variable> v;
  v.push_back(Bounded({frequency_name_, frequency_unit_, frequency_default_,
                       "excitation (stride) frequency; the phase is 2 pi f times the clock"},
                      0, kInf, /*lower_open=*/true));
  for (const Actuator& a : actuators_) {
    if (a.has_offset) {
      v.push_back({a.name + "_offset", a.unit, a.offset_default,
                   "constant term of the excitation of " + a.name});
    }
    for (const char* kind : {"sin", "cos"}) {
      const std::vector<double>& d = kind[0] == 's' ? a.sin_defaults : a.cos_defaults;
      for (int k = 1; k <= harmonics_; ++k) {
        v.push_back({std::string(kind) + a.name + "_" + std::to_string(k), a.unit,
                     k <= static_cast<int>(d.size()) ? d[static_cast<size_t>(k - 1)] : 0.0,
                     "amplitude of " + std::string(kind) + "(" + std::to_string(k) +
                         " phi) in the excitation of " + a.name});
      }
    }
  }
  return v;
}

}  // namespace hybridgait
