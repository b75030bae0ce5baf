// CVODE behind the Integrator interface. Facts about SUNDIALS 6.4 this relies on:
// CV_ADAMS needs an explicit fixed-point nonlinear solver (else CV_NLS_INIT_FAIL); after a root the
// returned y is interpolated and CVODE's internal time is already past it, so a jump needs
// CVodeReInit; ReInit resets CVODE's counters, so they are accumulated here before each one.
#include <cstdio>
#include <cstring>
#include <vector>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/sim/integrator.h"

namespace hybridgait {
namespace {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const Problem& problem, const SimulatorOptions& options, JacobianFn jacobian)
      : problem_(problem),
        rhs_user_(problem.RhsUser()),
        jacobian_(jacobian),
        roots_(static_cast<size_t>(problem.ng), 0) {
    Require(problem.ny > 0 && problem.rhs != nullptr, "CvodeIntegrator: empty problem");
    Require(!problem.integrator_checks_finite,
            "CvodeIntegrator: the right-hand side must test its values itself");
    Require(problem.ng == 0 || (problem.roots != nullptr && problem.directions != nullptr),
            "CvodeIntegrator: root functions need a callback and directions");
    Check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(problem.ny, ctx_);
    Require(y_ != nullptr, "CvodeIntegrator: N_VNew_Serial failed");
    N_VConst(0.0, y_);
    dky_ = N_VClone(y_);
    Require(dky_ != nullptr, "CvodeIntegrator: N_VClone failed");
    const bool bdf = options.method == IntegratorMethod::kBdf;
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx_);
    Require(mem_ != nullptr, "CvodeIntegrator: CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(mem_, &CvodeIntegrator::ErrorHandler, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem_, &CvodeIntegrator::Rhs, 0.0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSStolerances(mem_, options.rtol, options.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(mem_, options.max_steps), "CVodeSetMaxNumSteps");
    step_limit_ = options.max_steps;
    if (options.max_step > 0) Check(CVodeSetMaxStep(mem_, options.max_step), "CVodeSetMaxStep");
    if (bdf) {
      A_ = SUNDenseMatrix(problem.ny, problem.ny, ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      Require(A_ != nullptr && ls_ != nullptr, "CvodeIntegrator: dense linear solver failed");
      Check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      if (jacobian_ != nullptr) Check(CVodeSetJacFn(mem_, &CvodeIntegrator::Jac), "CVodeSetJacFn");
    } else {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      Require(nls_ != nullptr, "CvodeIntegrator: SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
    if (problem.ng > 0) {
      Check(CVodeRootInit(mem_, problem.ng, &CvodeIntegrator::Roots), "CVodeRootInit");
      std::vector<int> dirs(problem.directions, problem.directions + problem.ng);
      Check(CVodeSetRootDirection(mem_, dirs.data()), "CVodeSetRootDirection");
      // Inactive events are held at a constant by the simulator; that is not worth a warning.
      Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    }
    error_[0] = '\0';
  }

  ~CvodeIntegrator() override {
    // Order per SUNDIALS: integrator, solvers and matrix, vectors, context.
    CVodeFree(&mem_);
    if (nls_ != nullptr) SUNNonlinSolFree(nls_);
    if (ls_ != nullptr) SUNLinSolFree(ls_);
    if (A_ != nullptr) SUNMatDestroy(A_);
    if (dky_ != nullptr) N_VDestroy(dky_);
    if (y_ != nullptr) N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }

  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reset(double t0, const double* y0) override {
    Accumulate();
    std::memcpy(N_VGetArrayPointer(y_), y0, sizeof(double) * static_cast<size_t>(problem_.ny));
    const int flag = CVodeReInit(mem_, t0, y_);
    if (flag != CV_SUCCESS) reinit_failed_ = true;
    t_internal_ = t0;
  }

  void SetStopTime(double t_stop) override { CVodeSetStopTime(mem_, t_stop); }

  void SetStepLimit(long steps) override {
    if (steps != step_limit_) CVodeSetMaxNumSteps(mem_, steps);
    step_limit_ = steps;
  }

  Outcome Advance(double tout, double* t, double* y) override {
    if (reinit_failed_) {
      std::snprintf(error_, sizeof(error_), "CVodeReInit failed");
      return Outcome::kFailure;
    }
    double t_reached = 0;
    const int flag = CVode(mem_, tout, y_, &t_reached, CV_NORMAL);
    *t = t_reached;
    std::memcpy(y, N_VGetArrayPointer(y_), sizeof(double) * static_cast<size_t>(problem_.ny));
    CVodeGetCurrentTime(mem_, &t_internal_);
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(mem_, roots_.data());
      return Outcome::kRoot;
    }
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) return Outcome::kReachedTout;
    if (error_[0] == '\0') {
      std::snprintf(error_, sizeof(error_), "CVODE failed with flag %d", flag);
    }
    return Outcome::kFailure;
  }

  const int* roots_found() const override { return roots_.data(); }

  bool Interpolate(double t, double* y) const override {
    if (CVodeGetDky(mem_, t, 0, dky_) != CV_SUCCESS) return false;
    std::memcpy(y, N_VGetArrayPointer(dky_), sizeof(double) * static_cast<size_t>(problem_.ny));
    return true;
  }

  double last_step_start() const override {
    double h = 0;
    CVodeGetLastStep(mem_, &h);
    return t_internal_ - h;
  }

  void AddCounters(SimulationCounters* c) const override {
    long steps = 0, rhs = 0, g = 0;
    Current(&steps, &rhs, &g);
    c->steps += base_steps_ + steps;
    c->rhs_evals += base_rhs_ + rhs;
    c->root_evals += base_g_ + g;
  }

  const char* last_error() const override { return error_; }

 private:
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    return self->problem_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), self->rhs_user_);
  }
  static int Roots(double t, N_Vector y, double* g, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    return self->problem_.roots(t, N_VGetArrayPointer(y), g, self->problem_.user);
  }
  static int Jac(double t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector,
                 N_Vector, N_Vector) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    // SUNDIALS dense matrices are column-major, as the model's Jacobians.
    return self->jacobian_(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J), self->problem_.user);
  }
  static void ErrorHandler(int code, const char* module, const char* function, char* msg,
                           void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    std::snprintf(self->error_, sizeof(self->error_), "%s %s (flag %d): %s", module, function,
                  code, msg);
  }
  static void Check(int flag, const char* what) {
    if (flag < 0) throw Error(std::string("CVODE set-up failed in ") + what);
  }
  void Current(long* steps, long* rhs, long* g) const {
    CVodeGetNumSteps(mem_, steps);
    CVodeGetNumRhsEvals(mem_, rhs);
    if (problem_.ng > 0) CVodeGetNumGEvals(mem_, g);
  }
  void Accumulate() {
    long steps = 0, rhs = 0, g = 0;
    Current(&steps, &rhs, &g);
    base_steps_ += steps;
    base_rhs_ += rhs;
    base_g_ += g;
  }

  Problem problem_;
  void* rhs_user_;  // problem_.RhsUser()
  JacobianFn jacobian_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector dky_ = nullptr;  // dense-output buffer, made once
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNMatrix A_ = nullptr;
  std::vector<int> roots_;
  double t_internal_ = 0;
  long step_limit_ = 0;  // as last given to CVodeSetMaxNumSteps
  bool reinit_failed_ = false;
  long base_steps_ = 0, base_rhs_ = 0, base_g_ = 0;
  char error_[512];
};

}  // namespace

std::unique_ptr<Integrator> MakeCvodeIntegrator(const Integrator::Problem& problem,
                                                const SimulatorOptions& options,
                                                JacobianFn jacobian) {
  return std::make_unique<CvodeIntegrator>(problem, options, jacobian);
}

}  // namespace hybridgait
