// One Ipopt 3.11 solve of one start on the scaled model: the TNLP, options and status mapping.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include "nlp_detail.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::optimiser {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt treats |bound| >= 1e19 (nlp_*_bound_inf) as no bound.
constexpr double kIpoptInf = 1e20;

std::timed_mutex& ipoptMutex() {
  static std::timed_mutex m;  // MUMPS is not thread-safe: one Ipopt solve per process at a time
  return m;
}

// How often a solve waiting for another's checks its cancellation: a cancelled job waiting behind
// a long solve stops within this.
constexpr auto kIpoptWaitPoll = std::chrono::milliseconds(50);

// The process's Ipopt lock, waited for cancellably.
std::unique_lock<std::timed_mutex> lockIpopt() {
  std::unique_lock<std::timed_mutex> lock(ipoptMutex(), std::defer_lock);
  while (!lock.try_lock_for(kIpoptWaitPoll)) checkCancelled("the wait for another Ipopt solve");
  return lock;
}

double finiteOr(double v) { return std::isfinite(v) ? v : std::copysign(kIpoptInf, v); }

// The scaled problem as an Ipopt TNLP: variables u in [0, 1]^n, plus t for the epigraph; the
// constraints are the caller's, plus f_k - t <= 0 for the worst case. Dense Jacobian.
class DesignTnlp final : public Ipopt::TNLP {
 public:
  DesignTnlp(const NlpProblem& p, detail::ScaledModel& model, std::vector<double> u0, double t0,
             detail::StartContext& ctx)
      : p_(p), model_(model), u0_(std::move(u0)), t0_(t0), ctx_(ctx), worst_(p.aggregation == Aggregation::kWorstCase),
        nd_(p.variables.size()), mc_(p.constraints.size()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(nd_ + (worst_ ? 1 : 0));
    m = static_cast<Index>(mc_ + (worst_ ? p_.scenarios : 0));
    nnz_jac_g = n * m;
    nnz_h_lag = 0;  // limited-memory Hessian
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      const bool epigraph = static_cast<std::size_t>(j) == nd_;
      x_l[j] = epigraph ? -kIpoptInf : 0.0;
      x_u[j] = epigraph ? kIpoptInf : 1.0;
    }
    for (Index i = 0; i < m; ++i) {
      const auto k = static_cast<std::size_t>(i);
      g_l[i] = k < mc_ ? finiteOr(p_.constraints[k].lower) : -kIpoptInf;
      g_u[i] = k < mc_ ? finiteOr(p_.constraints[k].upper) : 0.0;
    }
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;  // no warm start: only x is known
    if (init_x) {
      std::copy(u0_.begin(), u0_.end(), x);
      if (worst_) x[nd_] = t0_;
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    if (worst_) {
      obj = x[nd_];
      return true;
    }
    const detail::Sample& s = model_.at(design(x));
    if (!s.ok) return failed(s.error);
    obj = s.objective;
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    if (worst_) {
      std::fill(grad, grad + n, 0.0);
      grad[nd_] = 1.0;  // d t / d t, analytic
      return true;
    }
    const detail::Derivatives& d = model_.derivativesAt(design(x));
    if (!d.ok) return failed(d.error);
    std::copy(d.aggregate.begin(), d.aggregate.end(), grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const detail::Sample& s = model_.at(design(x));
    if (!s.ok) return failed(s.error);
    std::copy(s.constraints.begin(), s.constraints.end(), g);
    if (worst_)
      for (std::size_t k = 0; k < p_.scenarios; ++k) g[mc_ + k] = s.objectives[k] - x[nd_];
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {  // structure only: dense, row-major
      for (Index i = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j) {
          rows[i * n + j] = i;
          cols[i * n + j] = j;
        }
      return true;
    }
    const detail::Derivatives& d = model_.derivativesAt(design(x));
    if (!d.ok) return failed(d.error);
    for (Index i = 0; i < m; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const std::vector<double>& row = k < mc_ ? d.constraints[k] : d.objectives[k - mc_];
      std::copy(row.begin(), row.end(), values + i * n);
      if (worst_) values[i * n + static_cast<Index>(nd_)] = k < mc_ ? 0.0 : -1.0;
    }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number inf_pr, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    NlpProgress pr;
    pr.start = ctx_.start;
    pr.iteration = iter;
    pr.evaluations = model_.evaluations();
    // Derivatives are requested only at accepted iterates, so the latest is the current one.
    const std::vector<double>& u = model_.latestDerivativePoint();
    const detail::Sample* s = u.empty() ? nullptr : &model_.at(u);
    pr.x = u.empty() ? model_.toNatural(u0_) : model_.toNatural(u);
    pr.objective = s && s->ok ? s->objective : obj;
    pr.infeasibility = s && s->ok ? s->infeasibility : inf_pr;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx_.began).count();
    pr.evaluations_per_second = seconds > 0.0 ? pr.evaluations / seconds : 0.0;
    ctx_.history->push_back(pr);
    if (ctx_.options->progress && !ctx_.options->progress(pr)) {
      ctx_.cancelled = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    ctx_.final_u = design(x);
  }

 private:
  std::vector<double> design(const Number* x) const {
    std::vector<double> u(x, x + nd_);
    for (double& v : u) v = std::clamp(v, 0.0, 1.0);  // bound_relax_factor 0 keeps it inside; be sure
    return u;
  }
  bool failed(const std::string& reason) {
    ctx_.last_failure = reason;
    return false;  // Ipopt shortens the step
  }

  const NlpProblem& p_;
  detail::ScaledModel& model_;
  std::vector<double> u0_;
  double t0_;
  detail::StartContext& ctx_;
  bool worst_;
  std::size_t nd_, mc_;
};

const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

// A too-small search direction at a feasible point is what finite differences often end with
// near the optimum: acceptable. Infeasible there, it is a failure.
NlpStatus mapStatus(Ipopt::ApplicationReturnStatus s, bool feasible) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return NlpStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found: return NlpStatus::kAcceptable;
    case Ipopt::Search_Direction_Becomes_Too_Small: return feasible ? NlpStatus::kAcceptable : NlpStatus::kFailed;
    case Ipopt::Maximum_Iterations_Exceeded: return NlpStatus::kMaxIterations;
    case Ipopt::User_Requested_Stop: return NlpStatus::kCancelled;
    case Ipopt::Infeasible_Problem_Detected: return NlpStatus::kInfeasible;
    case Ipopt::Invalid_Number_Detected: return NlpStatus::kEvaluationFailed;  // a derivative could not be had
    case Ipopt::Diverging_Iterates:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error: return NlpStatus::kFailed;
  }
  return NlpStatus::kFailed;
}

void setOptions(Ipopt::OptionsList& o, const NlpOptions& options) {
  // A rejected option is a bug of this file, not of the caller's input.
  auto check = [](bool ok, const char* name) {
    if (!ok) throw std::logic_error(std::string("Ipopt rejected option ") + name);
  };
  check(o.SetIntegerValue("print_level", 0), "print_level");  // progress goes through the callback
  check(o.SetStringValue("sb", "yes"), "sb");                 // no banner
  check(o.SetStringValue("hessian_approximation", "limited-memory"), "hessian_approximation");
  check(o.SetNumericValue("bound_relax_factor", 0.0), "bound_relax_factor");         // with honoured bounds:
  check(o.SetStringValue("honor_original_bounds", "yes"), "honor_original_bounds");  // never outside
  check(o.SetIntegerValue("max_iter", options.max_iterations), "max_iter");
  check(o.SetNumericValue("tol", options.tolerance), "tol");
  check(o.SetNumericValue("constr_viol_tol", options.constraint_tolerance), "constr_viol_tol");
  check(o.SetNumericValue("compl_inf_tol", options.complementarity_tolerance), "compl_inf_tol");
}

}  // namespace

namespace detail {

NlpStartResult solveStart(const NlpProblem& p, const NlpOptions& options, ScaledModel& model,
                          const std::vector<double>& x0, StartContext& ctx) {
  NlpStartResult r;
  r.start = x0;
  const int evaluations_before = model.evaluations();
  const std::vector<double> u0 = model.toScaled(x0);
  const detail::Sample s0 = model.at(u0);
  if (!s0.ok) {
    r.status = NlpStatus::kEvaluationFailed;
    r.message = "the model failed at the start point: " + s0.error;
    r.x = x0;
    r.evaluations = model.evaluations() - evaluations_before;
    return r;
  }

  Ipopt::ApplicationReturnStatus status;
  int iterations = 0;
  {
    const std::unique_lock<std::timed_mutex> lock = lockIpopt();
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
    app->RethrowNonIpoptException(true);  // the caller's exceptions reach the caller
    setOptions(*app->Options(), options);
    status = app->Initialize("");  // "": no ipopt.opt from the working directory
    if (status != Ipopt::Solve_Succeeded)
      throw std::runtime_error(std::string("Ipopt Initialize: ") + statusName(status));
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new DesignTnlp(p, model, u0, s0.objective, ctx);
    try {
      status = app->OptimizeTNLP(tnlp);
    } catch (const CancelledError&) {
      // Stopped inside an evaluation (RethrowNonIpoptException): as a stop at the callback, at
      // the last accepted iterate, whose sample the model still holds.
      status = Ipopt::User_Requested_Stop;
      ctx.cancelled = true;
      ctx.final_u = model.latestDerivativePoint();
    }
    if (Ipopt::IsValid(app->Statistics())) iterations = app->Statistics()->IterationCount();
    else if (!ctx.history->empty() && ctx.history->back().start == ctx.start)
      iterations = ctx.history->back().iteration;
  }

  // No snapping after a cancel: it would evaluate new points.
  const std::vector<double> u = ctx.final_u.empty() ? u0
                                : ctx.cancelled   ? ctx.final_u
                                                  : detail::snapToBounds(ctx.final_u, model, options);
  r.x = model.toNatural(u);
  detail::fill(r, model.at(u), options);
  r.status = mapStatus(status, r.feasible);
  r.message = std::string("Ipopt: ") + statusName(status);
  if (r.status == NlpStatus::kEvaluationFailed && !ctx.last_failure.empty())
    r.message += "; the model failed: " + ctx.last_failure;
  r.iterations = iterations;
  r.evaluations = model.evaluations() - evaluations_before;
  return r;
}

}  // namespace detail

}  // namespace wheelset::optimiser
