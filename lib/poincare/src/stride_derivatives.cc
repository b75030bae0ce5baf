#include "hybridgait/poincare/stride_derivatives.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "hybridgait/sim/integrator.h"
#include "hybridgait/sim/simulator.h"
#include "variational_model.h"

namespace hybridgait {

namespace {

using cycles_internal::AddParameterRate;
using cycles_internal::VariationalData;

// What the CVODES callbacks need: the variational data (model, the current segment's z and p,
// scratch), and scratch of their own.
struct CallbackData : VariationalData {
  Eigen::VectorXd f;  // scratch
  std::string last_error;
};

using Ws = CallbackData;

int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* ws = static_cast<Ws*>(user);
  ws->model->FlowMap(t, N_VGetArrayPointer(y), ws->z, ws->p, N_VGetArrayPointer(ydot));
  const double* d = N_VGetArrayPointer(ydot);
  for (int i = 0; i < ws->ny; ++i) {
    if (!std::isfinite(d[i])) return 1;  // recoverable: CVODES retries with a smaller step
  }
  return 0;
}

int Jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user, N_Vector, N_Vector,
        N_Vector) {
  auto* ws = static_cast<Ws*>(user);
  // SUNDenseMatrix storage is column-major, like FlowJacobian's output.
  ws->model->FlowJacobian(t, N_VGetArrayPointer(y), ws->z, ws->p, ws->f.data(),
                          SUNDenseMatrix_Data(jac));
  return 0;
}

// Sensitivity equations s_j' = (df/dy) s_j for the ny state columns, plus df/dp_k for the
// parameter columns. One Jacobian per call.
int SensRhs(int ns, sunrealtype t, N_Vector y, N_Vector /*ydot*/, N_Vector* ys, N_Vector* ysdot,
            void* user, N_Vector, N_Vector) {
  auto* ws = static_cast<Ws*>(user);
  const double* yv = N_VGetArrayPointer(y);
  ws->model->FlowJacobian(t, yv, ws->z, ws->p, ws->f.data(), ws->jac.data());
  for (int j = 0; j < ns; ++j) {
    Eigen::Map<const Eigen::VectorXd> sv(N_VGetArrayPointer(ys[j]), ws->ny);
    Eigen::Map<Eigen::VectorXd> sd(N_VGetArrayPointer(ysdot[j]), ws->ny);
    sd.noalias() = ws->jac * sv;
    if (j >= ws->ny) AddParameterRate(ws, ws->params[static_cast<size_t>(j - ws->ny)], t, yv, &sd);
  }
  return 0;
}

void ErrHandler(int code, const char* module, const char* function, char* msg, void* user) {
  auto* ws = static_cast<Ws*>(user);
  // Keep the reason; the library never prints (errors are reported in the result).
  ws->last_error = std::string(module) + "::" + function + " (" + std::to_string(code) + "): " + msg;
}

void Check(int flag, const char* what) {
  if (flag < 0) {
    throw Error(std::string("StrideSensitivity: ") + what + " failed with flag " +
                std::to_string(flag));
  }
}

}  // namespace

// CVODES memory for the state plus ny forward sensitivities, made once and re-initialised for every
// flow segment (CVodeReInit + CVodeSensReInit, as the simulator does after each jump).
// With the Dormand-Prince method, the same equations are integrated as one system by the
// simulator's explicit integrator instead (`explicit_integrator`, `u`), with the error test on the
// state and the sensitivities together, as CVODES does with CVodeSetSensErrCon; and the simulator
// runs them as a model of their own (`variational`) for a stride with its derivatives in one pass.
struct StrideSensitivity::Workspace : CallbackData {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector* ys = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  std::unique_ptr<Integrator> explicit_integrator;
  std::vector<double> u;  // [y; s_1; ...; s_ns]
  // One pass (Dormand-Prince): the variational model, its simulator and its simulation, made on
  // first use.
  std::unique_ptr<cycles_internal::VariationalModel> variational;
  std::unique_ptr<Simulator> variational_simulator;
  SimulationResult wide;
  Eigen::VectorXd u0;
  // Compose's buffers, sized on its first call, so that it allocates nothing after it.
  std::vector<std::pair<int, int>> groups;
  Eigen::MatrixXd phi, seg, tmp, jump, jk, tmp_jump, jump_p, tmp_jump_p, dyminus, dyend;
  Eigen::RowVectorXd dgdp, wrow;
  Eigen::VectorXd p_shift, ya, yb, za, ycur, yseg, yplus, fminus, fplus, fjump, dgdy, g, gp, zbuf,
      zcur, zm;

  // Compose's steps, on the buffers above (p, ns and params set).

  // The log's events in groups applied at the same time ([begin, end) into `groups`); each group
  // acts as one jump.
  void GroupEvents(const EventLog& log, double tol) {
    groups.clear();
    const int last = log.size() - 1;
    for (int k = 0; k <= last;) {
      int e = k + 1;
      while (e <= last && log[e].simultaneous && log[k].simultaneous &&
             std::abs(log[e].time - log[k].time) <= tol) {
        ++e;
      }
      groups.emplace_back(k, e);
      k = e;
    }
  }

  void SizeBuffers(const HybridModel& m, const Eigen::Ref<const Eigen::VectorXd>& p_vec) {
    const int states = m.ny(), npar = ns - states;
    for (Eigen::MatrixXd* x : {&phi, &seg, &tmp, &dyminus, &dyend}) x->resize(states, ns);
    for (Eigen::MatrixXd* x : {&jump, &jk, &tmp_jump}) x->resize(states, states);
    for (Eigen::MatrixXd* x : {&jump_p, &tmp_jump_p}) x->resize(states, npar);
    dgdp.resize(npar);
    wrow.resize(ns);
    for (Eigen::VectorXd* v : {&ya, &yb, &yseg, &yplus, &fminus, &fplus, &fjump, &dgdy}) {
      v->resize(states);
    }
    for (Eigen::VectorXd* v : {&za, &zbuf, &zm}) v->resize(m.nz());
    g.resize(m.ne());
    gp.resize(m.ne());
    p_shift = p_vec;
  }

  // Central differences in each selected parameter c (model index k, step h): evaluate(q, plus)
  // at p with p_k + h, evaluate(q, minus) at p_k - h, then use(c, h).
  template <typename Evaluate, typename Use>
  void ParameterDifferences(int npar, Eigen::VectorXd& plus, Eigen::VectorXd& minus,
                            Evaluate evaluate, Use use) {
    for (int c = 0; c < npar; ++c) {
      const int k = params[static_cast<size_t>(c)];
      const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
      p_shift[k] = p[k] + h;
      evaluate(p_shift.data(), plus);
      p_shift[k] = p[k] - h;
      evaluate(p_shift.data(), minus);
      p_shift[k] = p[k];
      use(c, h);
    }
  }

  // Event ev's guard along the flow at (t, ycur) with the discrete state before the jump (zm):
  // the flow into fminus, the guard's gradient into dgdy and its value into *gval, its explicit
  // time dependence by central differences of step ht into *dgdt (zero if autonomous); returns
  // dg/dt along the flow.
  double GuardRate(const HybridModel& m, int ev, double t, double ht, double* gval, double* dgdt) {
    m.FlowMap(t, ycur.data(), zm.data(), p, fminus.data());
    m.EventGradient(ev, t, ycur.data(), zm.data(), p, gval, dgdy.data());
    m.EventFunctions(t + ht, ycur.data(), zm.data(), p, g.data());
    m.EventFunctions(t - ht, ycur.data(), zm.data(), p, gp.data());
    *dgdt = (g[ev] - gp[ev]) / (2 * ht);
    return dgdy.dot(fminus) + *dgdt;
  }

  // Event ev, logged at *t1, located again on this integration's own trajectory: the logged time
  // carries the simulator's error (about rtol), and Phi is sensitive to where along the flow it is
  // taken (its rate is (df/dy) Phi). One Newton step on g(y(t)) = 0 moves phi, ycur and *t1 to the
  // crossing to first order; the rest is second order in an already tiny shift. Leaves the guard
  // there in fminus, dgdy, *gdot and dgdp (its explicit parameter dependence, by central
  // differences). False with out->message where the event grazes or is missed.
  bool LocateEvent(const HybridModel& m, int ev, double* t1, double* gdot, StrideDerivatives* out) {
    const int states = m.ny(), npar = ns - states;
    const double ht = 1e-6 * (1.0 + std::abs(*t1));
    double gval = 0, dgdt = 0;
    *gdot = GuardRate(m, ev, *t1, ht, &gval, &dgdt);
    const double scale = dgdy.norm() * fminus.norm() + std::abs(dgdt);
    if (!(std::abs(*gdot) > 1e-12 * scale) || !std::isfinite(*gdot)) {
      out->message = "event '" + m.events()[static_cast<size_t>(ev)].name + "' at t = " +
                     NumberForMessage(*t1, 6) +
                     " is grazing (dg/dt = 0 along the flow): the stride map is not "
                     "differentiable there";
      return false;
    }
    const double dt_fix = -gval / *gdot;
    if (!(std::abs(dt_fix) <= 1e-4 * (1.0 + std::abs(*t1)))) {
      out->message = "the sensitivity integration misses event '" +
                     m.events()[static_cast<size_t>(ev)].name + "' at t = " +
                     NumberForMessage(*t1, 6) + " by " + NumberForMessage(dt_fix, 6) +
                     " (the stride is too sensitive to its start state for the tolerances)";
      return false;
    }
    m.FlowJacobian(*t1, ycur.data(), zm.data(), p, fminus.data(), jk.data());
    tmp.noalias() = jk * phi;
    phi += tmp * dt_fix;
    // The parameter columns' own rate df/dp (central differences of the flow map in p).
    ParameterDifferences(
        npar, ya, yb,
        [&](const double* q, Eigen::VectorXd& rate) {
          m.FlowMap(*t1, ycur.data(), zm.data(), q, rate.data());
        },
        [&](int c, double h) { phi.col(states + c) += (ya - yb) * (dt_fix / (2 * h)); });
    ycur += fminus * dt_fix;
    *t1 += dt_fix;
    *gdot = GuardRate(m, ev, *t1, ht, &gval, &dgdt);
    // Explicit parameter dependence of the guard, by central differences of it in p.
    ParameterDifferences(
        npar, g, gp,
        [&](const double* q, Eigen::VectorXd& values) {
          m.EventFunctions(*t1, ycur.data(), zm.data(), q, values.data());
        },
        [&](int c, double h) { dgdp[c] = (g[ev] - gp[ev]) / (2 * h); });
    return true;
  }

  // The group [first, end) of the log at t1, from ycur: the composite jump J_last ... J_first
  // into `jump`, its parameter columns into `jump_p` (each map's, by central differences in p);
  // ycur and zcur after the group.
  void CompositeJump(const HybridModel& m, const EventLog& log, int first, int end, double t1) {
    const int npar = ns - m.ny();
    jump.setIdentity();
    jump_p.setZero();
    for (int k = first; k < end; ++k) {
      const int e = log[k].event;
      const double* zk = log.z_minus(k).data();
      m.JumpJacobian(e, t1, ycur.data(), zk, p, yplus.data(), zbuf.data(), jk.data());
      tmp_jump.noalias() = jk * jump;
      jump = tmp_jump;
      // Parameter columns of the composite jump: J_p <- J_k,y J_p + J_k,p.
      tmp_jump_p.noalias() = jk * jump_p;
      jump_p = tmp_jump_p;
      ParameterDifferences(
          npar, ya, yb,
          [&](const double* q, Eigen::VectorXd& y_after) {
            m.JumpMap(e, t1, ycur.data(), zk, q, y_after.data(), za.data());
          },
          [&](int c, double h) { jump_p.col(c) += (ya - yb) / (2 * h); });
      if (k + 1 < end) ycur = yplus;  // the next event of the group acts on this one's result
    }
    ycur = yplus;
    zcur = log.z_plus(end - 1);
  }

  ~Workspace() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (ys) N_VDestroyVectorArray(ys, ns);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// Where the composition gets each flow segment's end state and transition matrix from.
struct StrideSensitivity::SegmentSource {
  virtual ~SegmentSource() = default;
  // Flow segment `group` on [t0, t1] from ycur (after the previous group's jumps) with discrete
  // state z, ending at event `first_event` of the log: y(t1) into *y_end and
  // d y(t1) / d (y(t0), p_selected) (ny x ns) into *seg. False with out->message on failure.
  virtual bool Segment(int group, int first_event, double t0, double t1,
                       const Eigen::VectorXd& ycur, const Eigen::VectorXd& z,
                       Eigen::VectorXd* y_end, Eigen::MatrixXd* seg, StrideDerivatives* out) = 0;
};

// Two passes: every segment integrated again with its sensitivities (CVODES or Dormand-Prince).
struct StrideSensitivity::Integration final : StrideSensitivity::SegmentSource {
  explicit Integration(Workspace* w) : w_(*w) {}
  bool Segment(int group, int /*first_event*/, double t0, double t1, const Eigen::VectorXd& ycur,
               const Eigen::VectorXd& z, Eigen::VectorXd* y_end, Eigen::MatrixXd* seg,
               StrideDerivatives* out) override {
    Workspace& w = w_;
    const int ny = w.ny, ns = w.ns;
    w.z = z.data();
    if (w.explicit_integrator) {
      // Dormand-Prince on [y; S], S(t0) = [I, 0]; the stop time makes it end exactly at t1.
      std::fill(w.u.begin(), w.u.end(), 0.0);
      std::copy(ycur.data(), ycur.data() + ny, w.u.begin());
      for (int j = 0; j < ny; ++j) w.u[static_cast<size_t>(ny + j * ny + j)] = 1.0;
      Integrator& integ = *w.explicit_integrator;
      SimulationCounters before, after;
      integ.AddCounters(&before);
      integ.Reset(t0, w.u.data());
      integ.SetStopTime(t1);
      double tret = t0;
      const Integrator::Outcome outcome = integ.Advance(t1, &tret, w.u.data());
      integ.AddCounters(&after);
      out->sensitivity_steps += after.steps - before.steps;
      ++out->segments;
      if (outcome != Integrator::Outcome::kReachedTout || tret != t1) {
        out->message = "the Dormand-Prince sensitivity integration failed on flow segment " +
                       std::to_string(group) + " [" + NumberForMessage(t0, 6) + ", " +
                       NumberForMessage(t1, 6) + "]: " + integ.last_error();
        return false;
      }
      *seg = Eigen::Map<const Eigen::MatrixXd>(w.u.data() + ny, ny, ns);
      *y_end = Eigen::Map<const Eigen::VectorXd>(w.u.data(), ny);
      return true;
    }
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(w.y), ny) = ycur;
    for (int j = 0; j < ns; ++j) {
      Eigen::Map<Eigen::VectorXd> s(N_VGetArrayPointer(w.ys[j]), ny);
      s.setZero();
      if (j < ny) s[j] = 1.0;
    }
    w.last_error.clear();
    int flag = CVodeReInit(w.mem, t0, w.y);
    if (flag >= 0) flag = CVodeSensReInit(w.mem, CV_STAGGERED, w.ys);
    if (flag >= 0) flag = CVodeSetStopTime(w.mem, t1);
    sunrealtype tret = t0;
    while (flag >= 0 && tret < t1) {
      flag = CVode(w.mem, t1, w.y, &tret, CV_NORMAL);
      if (flag == CV_TSTOP_RETURN) break;
    }
    long steps = 0;
    CVodeGetNumSteps(w.mem, &steps);
    out->sensitivity_steps += steps;
    ++out->segments;
    if (flag < 0) {
      out->message = "CVODES sensitivity integration failed on flow segment " +
                     std::to_string(group) + " [" + NumberForMessage(t0, 6) + ", " +
                     NumberForMessage(t1, 6) + "]: " + w.last_error;
      return false;
    }
    flag = CVodeGetSens(w.mem, &tret, w.ys);
    if (flag < 0) {
      out->message = "CVodeGetSens failed: " + w.last_error;
      return false;
    }
    for (int j = 0; j < ns; ++j) {
      seg->col(j) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(w.ys[j]), ny);
    }
    *y_end = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(w.y), ny);
    return true;
  }

 private:
  Workspace& w_;
};

// One pass: the segments' transition matrices as the variational model's simulation logged them
// (u_minus of the first event of each group; S was reset to [I, 0] by the previous jump).
struct StrideSensitivity::VariationalLog final : StrideSensitivity::SegmentSource {
  VariationalLog(const EventLog& wide, int ny, int ns) : wide_(wide), ny_(ny), ns_(ns) {}
  bool Segment(int /*group*/, int first_event, double, double, const Eigen::VectorXd&,
               const Eigen::VectorXd&, Eigen::VectorXd* y_end, Eigen::MatrixXd* seg,
               StrideDerivatives* out) override {
    const Eigen::Map<const Eigen::VectorXd> u = wide_.y_minus(first_event);
    *y_end = u.head(ny_);
    *seg = Eigen::Map<const Eigen::MatrixXd>(u.data() + ny_, ny_, ns_);
    ++out->segments;
    return true;
  }

 private:
  const EventLog& wide_;
  int ny_, ns_;
};

StrideSensitivity::StrideSensitivity(const HybridModel& model, const SimulatorOptions& options,
                                     std::vector<int> parameters)
    : model_(model), options_(options), ws_(std::make_unique<Workspace>()) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument("StrideSensitivity: " + why);
  const int ny = model_.ny();
  Require(ny >= 1, "StrideSensitivity: model " + model_.name() + " has no continuous state");
  Workspace& w = *ws_;
  w.Init(model_, std::move(parameters));
  const int ns = w.ns;
  w.f.resize(ny);
  if (options_.method == IntegratorMethod::kDopri5) {
    Integrator::Problem problem;
    problem.ny = ny * (1 + ns);
    problem.rhs = cycles_internal::VariationalRhsFor(ny, ns);
    problem.user = static_cast<VariationalData*>(&w);
    w.explicit_integrator = MakeDopri5Integrator(problem, options_);
    w.u.assign(static_cast<size_t>(problem.ny), 0.0);
    return;
  }
  Check(SUNContext_Create(nullptr, &w.ctx), "SUNContext_Create");
  w.y = N_VNew_Serial(ny, w.ctx);
  N_VConst(0.0, w.y);
  w.ys = N_VCloneVectorArray(ns, w.y);
  for (int j = 0; j < ns; ++j) N_VConst(0.0, w.ys[j]);
  w.a = SUNDenseMatrix(ny, ny, w.ctx);
  w.ls = SUNLinSol_Dense(w.y, w.a, w.ctx);
  // Adams with Newton and the model's exact Jacobian: the sensitivity corrector reuses it.
  w.mem = CVodeCreate(CV_ADAMS, w.ctx);
  if (!w.y || !w.ys || !w.a || !w.ls || !w.mem) throw Error("StrideSensitivity: out of memory");
  Check(CVodeSetErrHandlerFn(w.mem, ErrHandler, static_cast<CallbackData*>(&w)), "CVodeSetErrHandlerFn");
  Check(CVodeInit(w.mem, Rhs, 0.0, w.y), "CVodeInit");
  Check(CVodeSetUserData(w.mem, static_cast<CallbackData*>(&w)), "CVodeSetUserData");
  Check(CVodeSStolerances(w.mem, options_.rtol, options_.atol), "CVodeSStolerances");
  Check(CVodeSetLinearSolver(w.mem, w.ls, w.a), "CVodeSetLinearSolver");
  Check(CVodeSetJacFn(w.mem, Jac), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(w.mem, options_.max_steps), "CVodeSetMaxNumSteps");
  if (options_.max_step > 0) Check(CVodeSetMaxStep(w.mem, options_.max_step), "CVodeSetMaxStep");
  Check(CVodeSensInit(w.mem, ns, CV_STAGGERED, SensRhs, w.ys), "CVodeSensInit");
  // Sensitivities take part in the error test, with tolerances estimated from the state's.
  Check(CVodeSensEEtolerances(w.mem), "CVodeSensEEtolerances");
  Check(CVodeSetSensErrCon(w.mem, SUNTRUE), "CVodeSetSensErrCon");
}

StrideSensitivity::~StrideSensitivity() = default;

bool StrideSensitivity::one_pass() const { return options_.method == IntegratorMethod::kDopri5; }

void StrideSensitivity::Compute(const StrideResult& stride, StrideDerivatives* out) {
  Require(stride.ok(), "StrideSensitivity::Compute: the stride did not complete (" +
                           std::string(ToString(stride.status)) + "); derivatives need a stride");
  Require(stride.y_start.size() == model_.ny(),
          "StrideSensitivity::Compute: stride of another model");
  Integration source(ws_.get());
  Compose(stride.simulation.events, stride.y_start, stride.z_start, stride.p, &source, out);
}

void StrideSensitivity::SimulateWithDerivatives(const Eigen::Ref<const Eigen::VectorXd>& y_start,
                                                const Eigen::Ref<const Eigen::VectorXd>& z_start,
                                                const Eigen::Ref<const Eigen::VectorXd>& p,
                                                int strides, SimulationResult* sim,
                                                StrideDerivatives* out) {
  Require(one_pass(), [] {
    return std::string("StrideSensitivity::SimulateWithDerivatives needs the Dormand-Prince "
                       "method (dopri5); with CVODE simulate the stride, then call Compute");
  });
  Workspace& w = *ws_;
  const int ny = w.ny, ns = w.ns, nz = model_.nz();
  Require(y_start.size() == ny, [&] {
    return "StrideSensitivity::SimulateWithDerivatives: y_start has " +
           std::to_string(y_start.size()) + " entries; model " + model_.name() + " has " +
           std::to_string(ny);
  });
  if (!w.variational) {
    w.variational = std::make_unique<cycles_internal::VariationalModel>(model_, w.params);
    w.variational_simulator = std::make_unique<Simulator>(*w.variational, options_);
    w.u0.setZero(static_cast<Eigen::Index>(ny) * (1 + ns));
  }
  // u(0) = [y_start; vec([I, 0])].
  w.u0.setZero();
  w.u0.head(ny) = y_start;
  for (int j = 0; j < ny; ++j) w.u0[ny + j * ny + j] = 1.0;
  SimulationResult& wide = w.wide;
  w.variational_simulator->Simulate(w.u0, z_start, p, strides, &wide);

  // What the simulator would have reported for the model itself: the y and z parts.
  sim->status = wide.status;
  sim->message = wide.message;
  sim->strides = wide.strides;
  sim->t_final = wide.t_final;
  sim->y_final.resize(ny);
  sim->y_final = wide.y_final.head(ny);
  sim->z_final.resize(nz);
  sim->z_final = wide.z_final;
  sim->counters = wide.counters;
  sim->options = wide.options;
  const EventLog& wl = wide.events;
  sim->events.Reset(ny, nz);
  sim->events.Reserve(wl.size());
  for (int k = 0; k < wl.size(); ++k) {
    sim->events.Append(wl[k], wl.y_minus(k).data(), wl.y_plus(k).data(), wl.z_minus(k).data(),
                       wl.z_plus(k).data());
  }
  sim->samples.Reset(ny, nz);
  for (int k = 0; k < wide.samples.size(); ++k) {
    sim->samples.Append(wide.samples.t(k), wide.samples.y(k).data(), wide.samples.z(k).data());
  }

  out->ok = false;
  out->segments = 0;
  out->sensitivity_steps = 0;
  if (!wide.ok()) {
    out->message = "the stride did not complete (" + std::string(ToString(wide.status)) +
                   "): " + wide.message;
    return;
  }
  VariationalLog source(wl, ny, ns);
  Compose(sim->events, y_start, z_start, p, &source, out);
  out->sensitivity_steps = wide.counters.steps;
}

void StrideSensitivity::Compose(const EventLog& log, const Eigen::Ref<const Eigen::VectorXd>& y_start,
                                const Eigen::Ref<const Eigen::VectorXd>& z_start,
                                const Eigen::Ref<const Eigen::VectorXd>& p_vec,
                                SegmentSource* source, StrideDerivatives* out) {
  const int ny = model_.ny();
  const double* p = p_vec.data();
  Workspace& w = *ws_;
  w.p = p;
  out->ok = false;
  out->message.clear();
  out->segments = 0;
  out->sensitivity_steps = 0;
  if (log.empty() || !log[log.size() - 1].ends_stride) {
    out->message = "the stride's event log does not end with a stride-ending event";
    return;
  }
  w.GroupEvents(log, options_.simultaneous_time_tol);
  const std::vector<std::pair<int, int>>& groups = w.groups;

  // d y(t) / d (y_start, p_selected), accumulated: ny state columns, then the parameter columns.
  // (The workspace's buffers: the same sizes every call, so no allocation after the first.)
  const int npar = w.ns - ny;
  Eigen::MatrixXd &phi = w.phi, &tmp = w.tmp, &jump = w.jump, &dyminus = w.dyminus,
                  &dyend = w.dyend;
  Eigen::RowVectorXd& wrow = w.wrow;
  Eigen::VectorXd &ycur = w.ycur, &fminus = w.fminus, &fplus = w.fplus, &fjump = w.fjump;
  w.SizeBuffers(model_, p_vec);
  phi.setIdentity();
  ycur = y_start;
  w.zcur = z_start;
  double t0 = 0;

  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const int first = groups[gi].first, end = groups[gi].second;
    double t1 = log[first].time;
    // ---- flow segment [t0, t1] from ycur with discrete state zcur ----
    if (t1 - t0 > 1e-12 * (1.0 + std::abs(t1))) {
      if (!source->Segment(static_cast<int>(gi), first, t0, t1, ycur, w.zcur, &w.yseg, &w.seg,
                           out)) {
        return;
      }
      // d y(t1)/d(y(t0), p) = [seg_y, seg_p]: phi <- seg_y phi + [0, seg_p].
      tmp.noalias() = w.seg.leftCols(ny) * phi;
      phi = tmp;
      phi.rightCols(npar) += w.seg.rightCols(npar);
      ycur = w.yseg;
    }
    // ---- the event group at t1: composite jump J = J_last ... J_first, at the event located
    // again on this integration's trajectory.
    w.zm = log.z_minus(first);
    double gdot = 0;
    if (!w.LocateEvent(model_, log[first].event, &t1, &gdot, out)) return;
    w.CompositeJump(model_, log, first, end, t1);
    wrow.noalias() = w.dgdy.transpose() * phi;  // / gdot: = -dT/d(y_start, p)
    wrow /= gdot;
    wrow.tail(npar) += w.dgdp / gdot;
    if (static_cast<int>(gi) + 1 < static_cast<int>(groups.size())) {
      // Saltation matrix: S = J + (f_plus - J f_minus) dg/dy / (dg/dt); for the parameter columns
      // the jump's own parameter derivative adds to it.
      model_.FlowMap(t1, ycur.data(), w.zcur.data(), p, fplus.data());
      fjump.noalias() = jump * fminus;
      fjump = fplus - fjump;
      tmp.noalias() = jump * phi;
      tmp.noalias() += fjump * wrow;
      phi = tmp;
      phi.rightCols(npar) += w.jump_p;
    } else {
      // The stride ends here, on the section: the end time moves with the start state.
      dyminus = phi;
      dyminus.noalias() -= fminus * wrow;
      dyend.noalias() = jump * dyminus;
      dyend.rightCols(npar) += w.jump_p;
      out->dtime_dystart = -wrow.head(ny);
      out->dyminus_dystart = dyminus.leftCols(ny);
      out->dyend_dystart = dyend.leftCols(ny);
      out->dtime_dp = -wrow.tail(npar);
      out->dyminus_dp = dyminus.rightCols(npar);
      out->dyend_dp = dyend.rightCols(npar);
    }
    t0 = t1;
  }
  if (!out->dyend_dystart.allFinite()) {
    out->message = "the stride-map derivatives are not finite";
    return;
  }
  out->ok = true;
}

}  // namespace hybridgait
