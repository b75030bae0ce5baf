#include "hybridgait/core/errors.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

namespace {
void Push(std::vector<double>& v, const double* x, int n) {
  for (int i = 0; i < n; ++i) v.push_back(x[i]);
}
}  // namespace

void EventLog::Reset(int ny, int nz) {
  ny_ = ny;
  nz_ = nz;
  records_.clear();
  y_minus_.clear();
  y_plus_.clear();
  z_minus_.clear();
  z_plus_.clear();
}

void EventLog::Reserve(int events) {
  const auto n = static_cast<size_t>(events);
  records_.reserve(n);
  y_minus_.reserve(n * static_cast<size_t>(ny_));
  y_plus_.reserve(n * static_cast<size_t>(ny_));
  z_minus_.reserve(n * static_cast<size_t>(nz_));
  z_plus_.reserve(n * static_cast<size_t>(nz_));
}

void EventLog::Append(const EventRecord& record, const double* y_minus, const double* y_plus,
                      const double* z_minus, const double* z_plus) {
  records_.push_back(record);
  Push(y_minus_, y_minus, ny_);
  Push(y_plus_, y_plus, ny_);
  Push(z_minus_, z_minus, nz_);
  Push(z_plus_, z_plus, nz_);
}

void Samples::Reset(int ny, int nz) {
  ny_ = ny;
  nz_ = nz;
  t_.clear();
  y_.clear();
  z_.clear();
}

void Samples::Append(double t, const double* y, const double* z) {
  t_.push_back(t);
  Push(y_, y, ny_);
  Push(z_, z, nz_);
}

double SimulationResult::StrideEndTime(int k) const {
  Require(k >= 0 && k < strides, "StrideEndTime: stride " + std::to_string(k) +
                                     " was not completed (" + std::to_string(strides) +
                                     " strides)");
  int seen = 0;
  for (int i = 0; i < events.size(); ++i) {
    if (events[i].ends_stride && seen++ == k) return events[i].time;
  }
  throw Error("StrideEndTime: event log has no end of stride " + std::to_string(k));
}

}  // namespace hybridgait
