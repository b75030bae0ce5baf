// The model contract's checks (hybridgait/poincare/model_check.h).
#include "hybridgait/poincare/model_check.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <random>
#include <sstream>

#include <Eigen/Core>

#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

std::string Text(const Vec& v) {
  std::ostringstream s;
  s.precision(10);
  s << "(";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ")";
  return s.str();
}

std::string Number(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

// One check's findings: the first failure is reported with its fix, the others are counted.
class Findings {
 public:
  void Fail(const std::string& message, const std::string& fix) {
    if (count_++ == 0) {
      message_ = message;
      fix_ = fix;
    }
  }
  void Skip(const std::string& why) { skipped_ = why; }
  int count() const { return count_; }
  ModelCheckResult Result(const std::string& name, const std::string& title) const {
    ModelCheckResult r;
    r.name = name;
    r.title = title;
    if (count_ > 0) {
      r.status = ModelCheckStatus::kFailed;
      r.message = message_;
      if (count_ > 1) r.message += " (and " + std::to_string(count_ - 1) + " more failures)";
      r.fix = fix_;
    } else if (!skipped_.empty()) {
      r.status = ModelCheckStatus::kSkipped;
      r.message = skipped_;
    }
    return r;
  }

 private:
  int count_ = 0;
  std::string message_, fix_, skipped_;
};

// Central finite-difference Jacobian of fn: R^n -> R^m at x. Step 1e-5 (1 + |x_j|): truncation
// error ~1e-10 |f'''|, round-off ~1e-11 |f|, both far below the 1e-6 tolerance of the checks.
Mat CentralDifference(const std::function<void(const Vec&, Vec*)>& fn, const Vec& x, int m) {
  Mat jac(m, x.size());
  Vec xp = x, xm = x, fp(m), fm(m);
  for (int j = 0; j < x.size(); ++j) {
    const double h = 1e-5 * (1.0 + std::abs(x[j]));
    xp = x;
    xm = x;
    xp[j] += h;
    xm[j] -= h;
    fn(xp, &fp);
    fn(xm, &fm);
    jac.col(j) = (fp - fm) / (xp[j] - xm[j]);
  }
  return jac;
}

// |exact - fd| <= 1e-6 max(1, largest |entry|), entry by entry; a failure names the worst entry
// by its row and column names.
void CompareJacobian(const Mat& exact, const Mat& fd, const Layout& rows, const Layout& cols,
                     const std::string& what, const std::string& fix, Findings* findings) {
  const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
  Eigen::Index r = 0, c = 0;
  const double worst = (exact - fd).cwiseAbs().maxCoeff(&r, &c);
  if (worst <= 1e-6 * scale && exact.allFinite()) return;
  const auto name = [](const Layout& layout, Eigen::Index i) {
    return i < layout.size() ? layout[static_cast<int>(i)].name : std::to_string(i);
  };
  findings->Fail(what + ": d " + (exact.rows() == 1 ? std::string("g") : name(rows, r)) + " / d " +
                     name(cols, c) + " is " + Number(exact(r, c)) +
                     ", central differences give " + Number(fd(r, c)) + " (tolerance " +
                     Number(1e-6 * scale) + ")",
                 fix);
}

class Checker {
 public:
  explicit Checker(const HybridModel& model)
      : m_(model),
        y0_(model.DefaultContinuousState()),
        z0_(model.DefaultDiscreteState()),
        p0_(model.DefaultParameters()) {
    // Never hand a model a null pointer, even for an empty layout.
    zbuf_.assign(static_cast<size_t>(std::max(1, m_.nz())), 0.0);
    for (int i = 0; i < std::min<int>(m_.nz(), static_cast<int>(z0_.size())); ++i) {
      zbuf_[static_cast<size_t>(i)] = z0_[i];
    }
    pbuf_.assign(static_cast<size_t>(std::max(1, m_.np())), 0.0);
    for (int i = 0; i < std::min<int>(m_.np(), static_cast<int>(p0_.size())); ++i) {
      pbuf_[static_cast<size_t>(i)] = p0_[i];
    }
  }

  // The sizes every other check relies on; the others are not run when this fails.
  bool SizesAgree() const {
    return m_.ny() > 0 && y0_.size() == m_.ny() && z0_.size() == m_.nz() &&
           p0_.size() == m_.np();
  }

  void Layouts(Findings* f) const {
    const std::string decl = "declare it in the model's constructor (its Layout, EventSpec or "
                             "SectionSpec; docs/model_authors_guide.md)";
    if (m_.name().empty()) f->Fail("the model has no name", decl);
    if (m_.description().empty()) f->Fail("the model has no description", decl);
    if (m_.ny() <= 0) f->Fail("the model has no continuous states", decl);
    if (m_.ne() <= 0) f->Fail("the model has no events (a stride must end with one)", decl);
    for (const Layout* layout : {&m_.continuous_states(), &m_.discrete_states(), &m_.parameters()}) {
      for (const Variable& v : layout->variables()) {
        if (v.unit.empty()) f->Fail(layout->kind() + " '" + v.name + "' has no unit", decl);
        if (v.description.empty()) {
          f->Fail(layout->kind() + " '" + v.name + "' has no description", decl);
        }
        if (!std::isfinite(v.default_value)) {
          f->Fail(layout->kind() + " '" + v.name + "' has the default " +
                      Number(v.default_value),
                  "give it a finite default");
        }
      }
    }
    for (const EventSpec& e : m_.events()) {
      if (e.name.empty()) f->Fail("an event has no name", decl);
      if (e.description.empty()) f->Fail("event '" + e.name + "' has no description", decl);
    }
    const SectionSpec& s = m_.section();
    if (s.periodic.empty()) f->Fail("the Poincare section has no periodic coordinates", decl);
    if (s.free.empty()) f->Fail("the Poincare section has no free coordinates", decl);
    if (s.description.empty()) f->Fail("the Poincare section has no description", decl);
    for (const std::vector<std::string>* names : {&s.free, &s.periodic, &s.dependent, &s.fixed}) {
      for (const std::string& n : *names) {
        if (!m_.continuous_states().Find(n)) {
          f->Fail("the Poincare section names '" + n + "', which is not a continuous state",
                  "name continuous states of the model in its SectionSpec");
        }
      }
    }
    for (const std::string& d : s.dependent) {
      if (std::count(s.free.begin(), s.free.end(), d) > 0) {
        f->Fail("'" + d + "' is both free and dependent on the section",
                "a dependent coordinate is computed by CompleteSection: leave it out of the free "
                "ones");
      }
    }
    if (y0_.size() != m_.ny() || z0_.size() != m_.nz() || p0_.size() != m_.np()) {
      f->Fail("the default state has " + std::to_string(y0_.size()) + " continuous and " +
                  std::to_string(z0_.size()) + " discrete entries, the layouts declare " +
                  std::to_string(m_.ny()) + " and " + std::to_string(m_.nz()),
              "return vectors of the layouts' sizes from DefaultContinuousState and "
              "DefaultDiscreteState");
    }
  }

  void Defaults(Findings* f) const {
    if (!y0_.allFinite()) {
      f->Fail("the default continuous state is " + Text(y0_), "give finite defaults");
    }
    if (!z0_.allFinite()) f->Fail("the default discrete state is " + Text(z0_), "give finite defaults");
    try {
      m_.CheckParameters(p());
    } catch (const std::exception& e) {
      f->Fail(std::string("the default parameters are refused: ") + e.what(),
              "make the parameters' defaults lie in the model's domain");
    }
    Vec rate(m_.ny()), g(std::max(1, m_.ne()));
    m_.FlowMap(0.0, y0_.data(), z(), p(), rate.data());
    if (!rate.allFinite()) {
      f->Fail("the flow map at the default state is " + Text(rate),
              "FlowMap must be finite at the default state (a singular mass matrix, a division "
              "by zero?)");
    }
    if (m_.ne() > 0) {
      m_.EventFunctions(0.0, y0_.data(), z(), p(), g.data());
      if (!g.allFinite()) {
        f->Fail("the event functions at the default state are " + Text(g),
                "EventFunctions must be finite at the default state");
      }
    }
    if (const auto energy = m_.MechanicalEnergy(y0_.data(), z(), p())) {
      if (!std::isfinite(*energy)) {
        f->Fail("the mechanical energy at the default state is " + Number(*energy),
                "MechanicalEnergy must be finite where it is declared");
      }
    }
  }

  void FlowJacobian(Findings* f) const {
    const int ny = m_.ny();
    const std::string fix =
        "FlowJacobian must be the derivative of FlowMap: fix the hand-written Jacobian, or "
        "derive both from one templated flow (ModelImpl)";
    for (const Vec& y : TestStates()) {
      Vec rate(ny), rate_jet(ny);
      Mat jac(ny, ny);
      m_.FlowMap(0.0, y.data(), z(), p(), rate.data());
      m_.FlowJacobian(0.0, y.data(), z(), p(), rate_jet.data(), jac.data());
      if (!((rate - rate_jet).cwiseAbs().maxCoeff() <=
            1e-14 * (1.0 + rate.cwiseAbs().maxCoeff()))) {
        f->Fail("FlowJacobian's value " + Text(rate_jet) + " is not FlowMap's " + Text(rate) +
                    " at y = " + Text(y),
                fix);
        continue;
      }
      const Mat fd = CentralDifference(
          [&](const Vec& x, Vec* out) { m_.FlowMap(0.0, x.data(), z(), p(), out->data()); }, y,
          ny);
      CompareJacobian(jac, fd, m_.continuous_states(), m_.continuous_states(),
                      "flow map at y = " + Text(y), fix, f);
    }
  }

  void EventGradients(Findings* f) const {
    const int ny = m_.ny(), ne = m_.ne();
    for (const Vec& y : TestStates()) {
      Vec g_all(ne);
      m_.EventFunctions(0.0, y.data(), z(), p(), g_all.data());
      for (int i = 0; i < ne; ++i) {
        const std::string fix = "EventGradient(" + std::to_string(i) +
                                ") must be the value and gradient of event function " +
                                std::to_string(i) + " of EventFunctions ('" + EventName(i) + "')";
        double g = 0;
        Mat grad(1, ny);
        m_.EventGradient(i, 0.0, y.data(), z(), p(), &g, grad.data());
        if (!(std::abs(g - g_all[i]) <= 1e-14 * (1.0 + std::abs(g_all[i])))) {
          f->Fail("event " + EventName(i) + ": EventGradient's value " + Number(g) +
                      " is not EventFunctions' " + Number(g_all[i]) + " at y = " + Text(y),
                  fix);
          continue;
        }
        const Mat fd = CentralDifference(
            [&](const Vec& x, Vec* out) {
              Vec all(ne);
              m_.EventFunctions(0.0, x.data(), z(), p(), all.data());
              (*out)[0] = all[i];
            },
            y, 1);
        CompareJacobian(grad, fd, m_.continuous_states(), m_.continuous_states(),
                        "event " + EventName(i) + " at y = " + Text(y), fix, f);
      }
    }
  }

  // A jump map need only be defined near its guard: a multibody impact map with complementarity
  // returns NaN where its solve fails (e.g. both feet at one point). States where the double jump
  // map is not finite at the point or anywhere in the difference stencil are skipped (the Jet and
  // double values must still agree there); every event must be checked at one state at least.
  void JumpJacobians(Findings* f) const {
    const int ny = m_.ny(), ne = m_.ne();
    std::vector<double> zp(zbuf_.size()), zp_jet(zbuf_.size());
    for (int i = 0; i < ne; ++i) {
      const std::string fix = "JumpJacobian(" + std::to_string(i) +
                              ") must be the value and derivative of JumpMap(" +
                              std::to_string(i) + ") ('" + EventName(i) +
                              "'): fix the hand-written Jacobian, or derive both from one "
                              "templated jump map (ModelImpl)";
      int checked = 0;
      for (const Vec& y : TestStates()) {
        Vec yp(ny), yp_jet(ny);
        Mat jac(ny, ny);
        const bool ends = m_.JumpMap(i, 0.0, y.data(), z(), p(), yp.data(), zp.data());
        const bool ends_jet =
            m_.JumpJacobian(i, 0.0, y.data(), z(), p(), yp_jet.data(), zp_jet.data(), jac.data());
        if (ends != ends_jet) {
          f->Fail("jump map " + EventName(i) + ": JumpMap says the stride " +
                      (ends ? "ends" : "goes on") + ", JumpJacobian that it " +
                      (ends_jet ? "ends" : "goes on") + ", at y = " + Text(y),
                  fix);
          continue;
        }
        if (yp.allFinite() != yp_jet.allFinite()) {
          f->Fail("jump map " + EventName(i) + " at y = " + Text(y) + ": JumpMap gives " +
                      Text(yp) + ", JumpJacobian " + Text(yp_jet),
                  fix);
          continue;
        }
        bool stencil_finite = yp.allFinite();
        const Mat fd = CentralDifference(
            [&](const Vec& x, Vec* out) {
              std::vector<double> zz(zbuf_.size());
              m_.JumpMap(i, 0.0, x.data(), z(), p(), out->data(), zz.data());
              stencil_finite = stencil_finite && out->allFinite();
            },
            y, ny);
        if (!stencil_finite) continue;
        ++checked;
        if (!((yp - yp_jet).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + yp.cwiseAbs().maxCoeff()))) {
          f->Fail("jump map " + EventName(i) + ": JumpJacobian's value " + Text(yp_jet) +
                      " is not JumpMap's " + Text(yp) + " at y = " + Text(y),
                  fix);
          continue;
        }
        CompareJacobian(jac, fd, m_.continuous_states(), m_.continuous_states(),
                        "jump map " + EventName(i) + " at y = " + Text(y), fix, f);
      }
      if (checked == 0) {
        f->Fail("jump map " + EventName(i) + " is not finite near any of the test states (the "
                    "default state and three perturbations of it)",
                "JumpMap must be finite near the default state, or the default state is far "
                "from the gait");
      }
    }
  }

  void SectionCompletion(Findings* f) const {
    const int ny = m_.ny();
    const std::vector<int> dependent = m_.continuous_states().IndicesOf(m_.section().dependent);
    const std::string fix_jac =
        "CompleteSectionJacobian must be the value and derivative of CompleteSection";
    for (const Vec& y : TestStates()) {
      Vec c(ny), cc(ny), c_jet(ny);
      Mat jac(ny, ny);
      m_.CompleteSection(y.data(), z(), p(), c.data());
      m_.CompleteSection(c.data(), z(), p(), cc.data());
      if (!((c - cc).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + c.cwiseAbs().maxCoeff()))) {
        f->Fail("completing the section twice changes the state: " + Text(c) + " then " +
                    Text(cc),
                "CompleteSection must compute the dependent coordinates from the others only");
      }
      for (int i = 0; i < ny; ++i) {
        if (std::find(dependent.begin(), dependent.end(), i) == dependent.end() && c[i] != y[i]) {
          f->Fail("CompleteSection changed '" + m_.continuous_states()[i].name +
                      "', which is not a dependent coordinate of the section",
                  "change only the section's dependent coordinates, or declare it dependent");
        }
      }
      m_.CompleteSectionJacobian(y.data(), z(), p(), c_jet.data(), jac.data());
      if (!((c - c_jet).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + c.cwiseAbs().maxCoeff()))) {
        f->Fail("CompleteSectionJacobian's value " + Text(c_jet) + " is not CompleteSection's " +
                    Text(c),
                fix_jac);
        continue;
      }
      const Mat fd = CentralDifference(
          [&](const Vec& x, Vec* out) { m_.CompleteSection(x.data(), z(), p(), out->data()); }, y,
          ny);
      CompareJacobian(jac, fd, m_.continuous_states(), m_.continuous_states(),
                      "section completion at y = " + Text(y), fix_jac, f);
    }
  }

  void JumpsLandOnSection(Findings* f) const {
    const int ny = m_.ny();
    int stride_ending = 0;
    std::vector<double> zp(zbuf_.size());
    for (int i = 0; i < m_.ne(); ++i) {
      for (Vec y : TestStates()) {
        // A guard that is constant in this discrete state (disarmed: Remy's -1) has no surface.
        Vec grad(ny);
        double g0 = 0;
        m_.EventGradient(i, 0.0, y.data(), z(), p(), &g0, grad.data());
        if (grad.squaredNorm() == 0 && !m_.EventActive(i, 0.0, y.data(), z(), p())) continue;
        if (!ProjectOntoGuard(i, &y)) {
          f->Fail("cannot find a state on the guard of event " + EventName(i) +
                      " by Newton steps from the default state",
                  "the event function must have a zero near the default state, with its "
                  "gradient from EventGradient");
          break;
        }
        Vec yp(ny), completed(ny);
        if (!m_.JumpMap(i, 0.0, y.data(), z(), p(), yp.data(), zp.data())) continue;
        ++stride_ending;
        if (!yp.allFinite()) {
          f->Fail("jump map " + EventName(i) + " from " + Text(y) + " on its guard gives " +
                      Text(yp),
                  "JumpMap must be finite on its guard");
          continue;
        }
        m_.CompleteSection(yp.data(), z(), p(), completed.data());
        if (!((completed - yp).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + yp.cwiseAbs().maxCoeff()))) {
          f->Fail("jump map " + EventName(i) + " from " + Text(y) + " gives " + Text(yp) +
                      ", which is off the Poincare section (completed: " + Text(completed) + ")",
                  "a stride-ending jump map must land on the section: its dependent coordinates "
                  "as CompleteSection computes them");
        }
      }
    }
    if (stride_ending == 0) {
      f->Fail("no event's jump map ends a stride (JumpMap returned false for every event on its "
              "guard)",
              "return true from the jump map of the event that ends a stride");
    }
  }

  void EventDirections(Findings* f) const {
    Vec g(m_.ne());
    m_.EventFunctions(0.0, y0_.data(), z(), p(), g.data());
    Vec yp(m_.ny());
    std::vector<double> zp(zbuf_.size());
    for (int i = 0; i < m_.ne(); ++i) {
      if (!m_.JumpMap(i, 0.0, y0_.data(), z(), p(), yp.data(), zp.data())) continue;
      if (!m_.EventActive(i, 0.0, y0_.data(), z(), p())) continue;
      // On the guard (g = 0) is allowed: the simulator never counts a crossing at a restart point.
      const Direction d = m_.events()[static_cast<size_t>(i)].direction;
      if ((d == Direction::kRising && g[i] > 0) || (d == Direction::kFalling && g[i] < 0)) {
        f->Fail(std::string(d == Direction::kRising ? "rising" : "falling") + " event " +
                    EventName(i) + " is active and already past its guard at the default state "
                    "(g = " + Number(g[i]) + ")",
                "the event's direction or sign is reversed, or EventActive arms it too early");
      }
    }
  }

  // From the default state as given (as `hybridgait simulate --strides 1` starts), not completed
  // on the section: a model may start elsewhere, a ball dropped from a height.
  void OneStride(Findings* f) const {
    Simulator simulator(m_);
    const SimulationResult r = simulator.Simulate(y0_, z0_, p0_, 1);
    if (!r.ok()) {
      f->Fail(std::string("one stride from the default state stopped: ") + ToString(r.status) +
                  (r.message.empty() ? "" : ": " + r.message),
              "the default state must start a stride that ends within t_max (a state near a "
              "gait)");
      return;
    }
    if (!r.y_final.allFinite()) {
      f->Fail("one stride from the default state ends at " + Text(r.y_final),
              "the flow and jump maps must stay finite along a stride");
      return;
    }
    int last = r.events.size() - 1;
    while (last >= 0 && !r.events[last].ends_stride) --last;
    if (last < 0) {
      f->Fail("the stride completed without a stride-ending event in its log",
              "return true from the jump map of the event that ends a stride");
      return;
    }
    const Vec y_minus = r.events.y_minus(last), z_minus = r.events.z_minus(last);
    const StrideEnds ends{y0_.data(),      z(),  y_minus.data(), z_minus.data(),
                          r.y_final.data(), r.z_final.size() ? r.z_final.data() : z(),
                          p(),             r.t_final};
    Vec outputs;
    StrideMap::OneStrideOutputs(m_, ends, &outputs);
    for (int k = 0; k < m_.num_outputs(); ++k) {
      const OutputSpec& out = m_.outputs()[static_cast<size_t>(k)];
      if (std::isfinite(outputs[k])) continue;
      if (out.combine == OutputSpec::Combine::kRatio) {
        const double den = outputs[m_.OutputIndex(out.denominator)];
        if (out.positive_denominator ? !(den > 0) : den == 0) continue;  // undefined there
      }
      f->Fail("stride output " + out.name + " of one stride from the default state is " +
                  Number(outputs[k]),
              "StrideOutputs must write a finite value of every output it declares");
    }
    if (const auto energy = m_.MechanicalEnergy(r.y_final.data(), ends.z_end, p())) {
      if (!std::isfinite(*energy)) {
        f->Fail("the mechanical energy at the end of the stride is " + Number(*energy),
                "MechanicalEnergy must be finite where it is declared");
      }
    }
  }

 private:
  const double* z() const { return zbuf_.data(); }
  const double* p() const { return pbuf_.data(); }
  std::string EventName(int i) const { return m_.events()[static_cast<size_t>(i)].name; }

  // The default state and a few seeded perturbations of it (the same ones on every run).
  std::vector<Vec> TestStates() const {
    std::vector<Vec> states{y0_};
    std::mt19937 rng(20261213);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 3; ++k) {
      Vec y = y0_;
      for (int i = 0; i < y.size(); ++i) y[i] += 0.05 * (1.0 + std::abs(y0_[i])) * normal(rng);
      states.push_back(y);
    }
    return states;
  }

  // A state on the guard of `event`, found by Newton steps from y along the guard's gradient.
  bool ProjectOntoGuard(int event, Vec* y) const {
    Vec grad(m_.ny());
    for (int it = 0; it < 50; ++it) {
      double g = 0;
      m_.EventGradient(event, 0.0, y->data(), z(), p(), &g, grad.data());
      if (std::abs(g) <= 1e-14 * (1.0 + y->cwiseAbs().maxCoeff())) return true;
      const double n2 = grad.squaredNorm();
      if (!(n2 > 0)) return false;
      *y -= (g / n2) * grad;
    }
    return false;
  }

  const HybridModel& m_;
  const Vec y0_, z0_, p0_;
  std::vector<double> zbuf_, pbuf_;
};

struct CheckSpec {
  const char* name;
  const char* title;
  void (Checker::*run)(Findings*) const;
};

const CheckSpec kChecks[] = {
    {"layouts", "names, units and descriptions declared; the section names states", &Checker::Layouts},
    {"defaults", "default state and parameters valid; flow, events and energy finite there",
     &Checker::Defaults},
    {"flow_jacobian", "FlowJacobian against central differences of FlowMap", &Checker::FlowJacobian},
    {"event_gradients", "EventGradient against central differences of EventFunctions",
     &Checker::EventGradients},
    {"jump_jacobians", "JumpJacobian against central differences of JumpMap",
     &Checker::JumpJacobians},
    {"section_completion", "CompleteSection a projection, its Jacobian against central differences",
     &Checker::SectionCompletion},
    {"jumps_land_on_section", "stride-ending jump maps land on the Poincare section",
     &Checker::JumpsLandOnSection},
    {"event_directions", "stride-ending events not already past their guards at the default state",
     &Checker::EventDirections},
    {"one_stride", "one stride from the default state completes; outputs and energy finite",
     &Checker::OneStride},
};

}  // namespace

const std::vector<std::string>& ModelCheckNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const CheckSpec& c : kChecks) n.push_back(c.name);
    return n;
  }();
  return names;
}

std::vector<ModelCheckResult> CheckModel(const HybridModel& model,
                                         const ModelCheckOptions& options) {
  const Checker checker(model);
  const bool sizes = checker.SizesAgree();
  std::vector<ModelCheckResult> results;
  for (const CheckSpec& c : kChecks) {
    Findings findings;
    const bool first = c.run == &Checker::Layouts;
    if (!first && !sizes) {
      findings.Skip("the layouts and the default state disagree in size (see layouts)");
    } else if (c.run == &Checker::OneStride && !options.simulate) {
      findings.Skip("not simulated (ModelCheckOptions::simulate)");
    } else {
      try {
        (checker.*c.run)(&findings);
      } catch (const std::exception& e) {
        findings.Fail(std::string("the model threw: ") + e.what(),
                      "a model's maps must not throw (the hot path has no exceptions)");
      }
    }
    results.push_back(findings.Result(c.name, c.title));
  }
  return results;
}

}  // namespace hybridgait
