// The smooth baseline's planner: the Ipopt problem (Q and its gradient, Danskin's or central
// differences, over the patches' parameters), its restarts and its statuses. Longer than one room:
// the Ipopt TNLP's callbacks are one class, read together with the restart loop that drives them.
#include "smooth_ipopt/smooth_planner.h"

// Ipopt's headers use HAVE_CSTDDEF etc. from pkg-config's flags.
#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpJournalist.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include "smooth_ipopt/project.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/planner/worker_pool.h"
#include "trigrasp/quality/quality_gradient.h"

namespace trigrasp::smooth {

namespace {

constexpr double kIpoptInf = 1e20;  // beyond Ipopt's nlp_{lower,upper}_bound_inf (1e19)
constexpr int kMumpsMemPercent = 5;
constexpr int kMaxTrialSteps = 5;

// Why the gradient of the exact Q, not a smooth surrogate: Q is the minimum over the
// hull's facets of their distance to the origin, so it is smooth wherever one facet (with a fixed
// vertex set) is nearest, with a kink where facets tie -- and the optimum of a max-min problem
// usually sits on such a tie. A soft-min surrogate needs every facet (the fast evaluator builds
// only those near the origin) and optimises a different function, whose optimum must then be
// re-evaluated; the exact Q's gradient (Danskin's, SmoothGradient::kAnalytic, or central
// differences of Q, kFiniteDifference) is the true gradient of the active piece, makes every
// value Ipopt sees the value the walker would compute, and shows the baseline exactly the
// non-smoothness a gradient method on patches ([18]) faces.

// Collects Ipopt's journal output (the derivative checker's report) in a string.
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal(Ipopt::EJournalLevel level, std::string* out)
      : Ipopt::Journal("trigrasp_string", level), out_(out) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    out_->append(str);
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[4096];
    std::vsnprintf(buffer, sizeof(buffer), format, ap);
    out_->append(buffer);
  }
  void FlushBufferImpl() override {}

 private:
  std::string* out_;
};

struct Constraint {
  int contact;
  LinearConstraint c;
};

// Ipopt's MUMPS linear solver is not thread-safe in this Ipopt (3.11), so a solve holds one
// process-wide mutex -- except while Ipopt calls back for Q and its gradient, where nearly all the
// time goes and no MUMPS code runs: the callbacks release it, so solves on several threads
// interleave their linear algebra but never run it concurrently.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

// Releases a held lock for the scope of a callback.
class Unlocked {
 public:
  explicit Unlocked(std::unique_lock<std::mutex>* lock) : lock_(lock) {
    if (lock_ != nullptr && lock_->owns_lock()) {
      lock_->unlock();
    } else {
      lock_ = nullptr;
    }
  }
  ~Unlocked() {
    if (lock_ != nullptr) lock_->lock();
  }
  Unlocked(const Unlocked&) = delete;
  Unlocked& operator=(const Unlocked&) = delete;

 private:
  std::unique_lock<std::mutex>* lock_;
};

class GraspNlp : public Ipopt::TNLP {
 public:
  GraspNlp(const PatchSet& patches, std::vector<PatchContact> start, const GraspModel& model,
           const SmoothOptions& options)
      : patches_(patches), start_(std::move(start)), model_(model), options_(options) {
    quality_options_ = GraspQualityOptions(model_, options_.metric, options_.evaluator);
    n_ = static_cast<int>(start_.size());
    for (int i = 0; i < n_; ++i) {
      const Patch& patch = patches_.ById(start_[i].patch);
      patch_of_.push_back(&patch);
      for (const LinearConstraint& c : patch.constraints) constraints_.push_back({i, c});
    }
  }

  // Q at parameters x (2n values), each contact clamped into its domain. NaN when a contact has
  // no normal (a singular Bezier corner) or the evaluator refuses the wrenches. The wrenches and
  // the evaluation are kept for AnalyticGradient: Ipopt asks for the gradient at the point whose
  // value it has just taken, and Danskin's gradient needs that evaluation, not a second one.
  double Quality(const double* x) {
    ++evaluations_;
    last_x_.assign(x, x + 2 * n_);
    last_valid_ = false;
    last_result_ = QualityResult();
    std::vector<Contact> contacts(n_);
    for (int i = 0; i < n_; ++i) {
      contacts[i] = ContactOf(i, Eigen::Vector2d(x[2 * i], x[2 * i + 1]));
      if (!(std::abs(contacts[i].n_out.norm() - 1.0) < 1e-9)) {
        return std::numeric_limits<double>::quiet_NaN();
      }
    }
    try {
      last_wrenches_ = ContactWrenches(contacts, model_);
      last_result_ = EvaluateQuality(last_wrenches_, quality_options_);
      last_valid_ = true;
    } catch (const std::exception&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return last_result_.q;
  }

  // Whether the last Quality call was at exactly x and answered.
  bool LastEvaluatedAt(const double* x) const {
    return last_valid_ && std::equal(last_x_.begin(), last_x_.end(), x);
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = 2 * n_;
    m = static_cast<Ipopt::Index>(constraints_.size());
    nnz_jac_g = 2 * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (int i = 0; i < n_; ++i) {
      for (int k = 0; k < 2; ++k) {
        const double lo = patch_of_[i]->lower[k], hi = patch_of_[i]->upper[k];
        x_l[2 * i + k] = std::isfinite(lo) ? lo : -kIpoptInf;
        x_u[2 * i + k] = std::isfinite(hi) ? hi : kIpoptInf;
      }
    }
    for (int k = 0; k < m; ++k) {
      g_l[k] = -kIpoptInf;
      g_u[k] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (int i = 0; i < n_; ++i) {
      x[2 * i] = start_[i].uv[0];
      x[2 * i + 1] = start_[i].uv[1];
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    const Unlocked unlocked(lock_);
    const double q = Quality(x);
    if (!std::isfinite(q)) return false;
    obj_value = -q;
    return true;
  }

  // The contact at parameters uv of contact i's patch (clamped into its domain).
  Contact ContactOf(int i, const Eigen::Vector2d& uv) const {
    const Eigen::Vector2d c = patch_of_[i]->Clamp(uv);
    return Contact{patch_of_[i]->Point(c), patch_of_[i]->Normal(c)};
  }

  // The central-difference bracket [lo, hi] of parameter k at x: central where both sides are
  // in the box, one-sided at a bound; false (and no bracket) when the box is a point there.
  bool Bracket(const Ipopt::Number* x, int k, double* lo, double* hi) const {
    const Patch& patch = *patch_of_[k / 2];
    const int c = k % 2;
    const double h = options_.fd_step * patch.scale[c];
    *hi = std::min(x[k] + h, patch.upper[c]);
    *lo = std::max(x[k] - h, patch.lower[c]);
    return *hi > *lo;
  }

  // SmoothGradient::kAnalytic: dQ/duv = sum_k dQ/dw_k . dw_k/duv. False when Q has no facet to
  // follow at x (the caller then falls back to finite differences of Q).
  bool AnalyticGradient(const Ipopt::Number* x, Ipopt::Number* grad_f) {
    if (!LastEvaluatedAt(x) && !std::isfinite(Quality(x))) return false;
    QualityGradient g;
    try {
      g = QualityGradientOf(last_wrenches_, last_result_, quality_options_);
    } catch (const std::exception&) {
      return false;
    }
    if (!g.valid) return false;
    const int m = model_.wrenches_per_contact();
    Wrenches plus, minus;
    for (int i = 0; i < n_; ++i) {
      for (int c = 0; c < 2; ++c) {
        const int k = 2 * i + c;
        double lo, hi;
        if (!Bracket(x, k, &lo, &hi)) {
          grad_f[k] = 0.0;
          continue;
        }
        Eigen::Vector2d uv(x[2 * i], x[2 * i + 1]);
        uv[c] = hi;
        const Contact up = ContactOf(i, uv);
        uv[c] = lo;
        const Contact down = ContactOf(i, uv);
        if (!(std::abs(up.n_out.norm() - 1.0) < 1e-9 && std::abs(down.n_out.norm() - 1.0) < 1e-9)) {
          return false;
        }
        ContactWrenchesOf(up, model_, &plus);
        ContactWrenchesOf(down, model_, &minus);
        const Wrenches dW = (plus - minus) / (hi - lo);
        double dq = 0.0;
        for (int e = 0; e < m; ++e) dq += g.dq_dw.col(i * m + e).dot(dW.col(e));
        grad_f[k] = -dq;
      }
    }
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    const Unlocked unlocked(lock_);
    if (options_.gradient == SmoothGradient::kAnalytic && AnalyticGradient(x, grad_f)) {
      return true;
    }
    std::vector<double> y(x, x + n);
    for (int k = 0; k < n; ++k) {
      double lo, hi;
      if (!Bracket(x, k, &lo, &hi)) {
        grad_f[k] = 0.0;
        continue;
      }
      y[k] = hi;
      const double q_hi = Quality(y.data());
      y[k] = lo;
      const double q_lo = Quality(y.data());
      y[k] = x[k];
      if (!std::isfinite(q_hi) || !std::isfinite(q_lo)) return false;
      grad_f[k] = -(q_hi - q_lo) / (hi - lo);
    }
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    for (int k = 0; k < m; ++k) {
      const Constraint& c = constraints_[k];
      g[k] = c.c.a[0] * x[2 * c.contact] + c.c.a[1] * x[2 * c.contact + 1] - c.c.b;
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* i_row, Ipopt::Index* j_col, Ipopt::Number* values) override {
    for (int k = 0; k < m; ++k) {
      const Constraint& c = constraints_[k];
      if (values == nullptr) {
        i_row[2 * k] = k;
        j_col[2 * k] = 2 * c.contact;
        i_row[2 * k + 1] = k;
        j_col[2 * k + 1] = 2 * c.contact + 1;
      } else {
        values[2 * k] = c.c.a[0];
        values[2 * k + 1] = c.c.a[1];
      }
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
              Ipopt::Number*) override {
    return false;  // limited-memory Hessian
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    iterations_ = std::max(iterations_, static_cast<int>(iter));
    ++since_progress_;
    Track(mode, obj_value, ip_data, ip_cq);
    // The stop rule (SmoothOptions::stall_iterations). Restoration iterations count as
    // iterations without progress: their objective is not Q.
    if (options_.stall_iterations > 0 && since_progress_ >= options_.stall_iterations) {
      stalled_ = true;
      return false;  // Ipopt ends with User_Requested_Stop
    }
    return true;
  }

  // Keeps the best iterate and, for the stop rule, when best Q last rose by more than
  // stall_tolerance above its value then.
  void Track(Ipopt::AlgorithmMode mode, double obj_value, const Ipopt::IpoptData* ip_data,
             Ipopt::IpoptCalculatedQuantities* ip_cq) {
    if (mode != Ipopt::RegularMode || ip_data == nullptr || ip_cq == nullptr) return;
    // The current iterate in the TNLP's own variables (the adapter may reorder them).
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP()));
    if (orig == nullptr) return;
    auto* adapter = dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp()));
    if (adapter == nullptr) return;
    std::vector<double> x(2 * n_);
    adapter->ResortX(*ip_data->curr()->x(), x.data());
    const double q = -obj_value;
    if (std::isfinite(q) && q > best_q_) {
      best_q_ = q;
      best_x_ = x;
    }
    if (std::isfinite(q) && q > progress_q_ + options_.stall_tolerance) {
      progress_q_ = q;
      since_progress_ = 0;
    }
    if (options_.record_path) iterates_.push_back(x);
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    final_x_.assign(x, x + n);
  }

  std::unique_lock<std::mutex>* lock_ = nullptr;  // the solve's hold on IpoptMutex
  int n_ = 0;
  const PatchSet& patches_;
  std::vector<PatchContact> start_;
  GraspModel model_;
  SmoothOptions options_;
  QualityOptions quality_options_;
  // The last evaluation (Quality): its parameters, wrenches and result, valid when it answered.
  std::vector<double> last_x_;
  Wrenches last_wrenches_;
  QualityResult last_result_;
  bool last_valid_ = false;
  std::vector<const Patch*> patch_of_;
  std::vector<Constraint> constraints_;
  long evaluations_ = 0;
  int iterations_ = 0;
  double best_q_ = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
  // The stop rule: best Q when it last rose by more than stall_tolerance, the iterations since,
  // and whether the rule ended the solve.
  double progress_q_ = -std::numeric_limits<double>::infinity();
  int since_progress_ = 0;
  bool stalled_ = false;
  std::vector<double> final_x_;
  std::vector<std::vector<double>> iterates_;
};

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

SolveStatus StatusOf(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kConverged;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Restoration_Failed:
      return SolveStatus::kStalled;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kIterationLimit;
    case Ipopt::Infeasible_Problem_Detected:
      return SolveStatus::kInfeasible;
    default:
      return SolveStatus::kFailure;
  }
}

std::vector<PatchContact> ToContacts(const std::vector<PatchContact>& like, const double* x) {
  std::vector<PatchContact> out = like;
  for (size_t i = 0; i < out.size(); ++i) out[i].uv = Eigen::Vector2d(x[2 * i], x[2 * i + 1]);
  return out;
}

}  // namespace

const char* SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kStalled:
      return "stalled";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kFailure:
      return "failure";
  }
  return "failure";
}

const char* SmoothGradientName(SmoothGradient g) {
  return g == SmoothGradient::kAnalytic ? "analytic" : "fd";
}

bool SmoothOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (max_iterations < 0)
    return fail("max_iterations must be >= 0, got " + std::to_string(max_iterations));
  if (!(tolerance > 0.0))
    return fail("tolerance must be positive, got " + FormatShortest(tolerance));
  if (!(fd_step > 0.0 && fd_step < 0.1)) {
    return fail("fd_step must be in (0, 0.1), got " + FormatShortest(fd_step));
  }
  if (stall_iterations < 0) {
    return fail("stall_iterations must be >= 0, got " + std::to_string(stall_iterations));
  }
  if (!(stall_tolerance >= 0.0 && std::isfinite(stall_tolerance))) {
    return fail("stall_tolerance must be finite and >= 0, got " + FormatShortest(stall_tolerance));
  }
  return true;
}

bool SmoothEpisodeOptions::IsValid(std::string* error) const {
  if (!planner.IsValid(error) || !solver.IsValid(error)) return false;
  if (!assign.empty() && static_cast<int>(assign.size()) != planner.fingers) {
    if (error != nullptr) {
      *error = "assign has " + std::to_string(assign.size()) + " patches for " +
               std::to_string(planner.fingers) + " fingers";
    }
    return false;
  }
  return true;
}

Contact PatchContactAt(const PatchSet& patches, const PatchContact& contact) {
  const Patch& patch = patches.ById(contact.patch);
  const Eigen::Vector2d uv = patch.Clamp(contact.uv);
  Contact c;
  c.p = patch.Point(uv);
  c.n_out = patch.Normal(uv);
  return c;
}

double PatchGraspQuality(const PatchSet& patches, const std::vector<PatchContact>& contacts,
                         const GraspModel& model, const SmoothOptions& options) {
  std::vector<Contact> cs;
  for (const PatchContact& c : contacts) cs.push_back(PatchContactAt(patches, c));
  return GraspQuality(cs, model, options.metric, options.evaluator).q;
}

SmoothSolveResult OptimizeOnPatches(const PatchSet& patches, const std::vector<PatchContact>& start,
                                    const GraspModel& model, const SmoothOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  if (start.empty()) throw InputError("smooth: no contacts to optimise");
  for (const PatchContact& c : start) patches.IndexOf(c.patch);
  const auto t0 = std::chrono::steady_clock::now();

  SmoothSolveResult result;
  result.start = start;
  for (PatchContact& c : result.start) c.uv = patches.ById(c.patch).Clamp(c.uv);

  Ipopt::SmartPtr<GraspNlp> nlp = new GraspNlp(patches, result.start, model, options);
  std::vector<double> x0;
  for (const PatchContact& c : result.start) {
    x0.push_back(c.uv[0]);
    x0.push_back(c.uv[1]);
  }
  result.start_q = nlp->Quality(x0.data());

  Ipopt::ApplicationReturnStatus status;
  {
    std::unique_lock<std::mutex> lock(IpoptMutex());
    nlp->lock_ = &lock;
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    // The same L-BFGS step through one factorisation of the augmented system extended by the
    // low-rank update, instead of the Sherman-Morrison formula's solve per update column: on a
    // system of a few dozen rows MUMPS costs about the same per call whatever it does, so the
    // number of calls is what counts.
    app->Options()->SetStringValue("limited_memory_aug_solver", "extended");
    // MUMPS' workspace: Ipopt's default of 1000% over MUMPS' estimate makes each factorisation of
    // these small systems allocate and return fresh pages to the system (the solve's system time);
    // Ipopt raises the percentage whenever MUMPS reports too little.
    app->Options()->SetIntegerValue("mumps_mem_percent", kMumpsMemPercent);
    // At a kink of Q (facets tying, typically at its optimum) the quasi-Newton step finds no
    // ascent, and with no constraint violation to bound the step from below the line search
    // halves it until the change is lost in rounding: dozens of evaluations of Q for no move.
    // After kMaxTrialSteps trials the step is taken as it is (the best iterate is kept, and the
    // stop rule ends a solve that no longer rises).
    app->Options()->SetIntegerValue("accept_after_max_steps", kMaxTrialSteps);
    // No second-order corrections: they correct a trial step for the curvature of the constraints,
    // and these constraints (the boxes and the polygons' edges) are linear, so a correction cannot
    // lower their violation; each one cost a solve and an evaluation of Q, in the line search of
    // nearly every iteration at a kink of Q, and was almost never the step taken.
    app->Options()->SetIntegerValue("max_soc", 0);
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("jac_d_constant", "yes");
    app->Options()->SetNumericValue("bound_relax_factor", 0.0);
    app->Options()->SetStringValue("honor_original_bounds", "yes");
    app->Options()->SetIntegerValue("max_iter", options.max_iterations);
    app->Options()->SetNumericValue("tol", options.tolerance);
    app->Options()->SetNumericValue("acceptable_tol", 100.0 * options.tolerance);
    app->Options()->SetIntegerValue("acceptable_iter", 5);
    // A fixed fill-reducing ordering for MUMPS (approximate minimum degree): with the automatic
    // choice a restart's path depended on the solves that ran before it in the process. (A BLAS
    // whose rounding depends on where its arrays lie in memory, such as ATLAS, still can make it
    // depend on them: the path of a solve at a kink of Q follows the last bits.)
    app->Options()->SetIntegerValue("mumps_pivot_order", 0);
    if (options.derivative_test) {
      app->Options()->SetStringValue("derivative_test", "first-order");
      app->Options()->SetNumericValue("derivative_test_perturbation", 1e-7);
      app->Options()->SetNumericValue("derivative_test_tol", 1e-3);
      app->Options()->SetNumericValue("point_perturbation_radius", 0.0);
      Ipopt::SmartPtr<Ipopt::Journal> journal =
          new StringJournal(Ipopt::J_SUMMARY, &result.derivative_report);
      app->Jnlst()->AddJournal(journal);
    }
    // No options file: an ipopt.opt in the working directory would change the solves behind the
    // settings the records name.
    status = app->Initialize("");
    if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(nlp);
    nlp->lock_ = nullptr;
  }
  result.ipopt_code = static_cast<int>(status);
  result.ipopt_status = IpoptStatusName(status);
  result.status = nlp->stalled_ && status == Ipopt::User_Requested_Stop ? SolveStatus::kStalled
                                                                        : StatusOf(status);
  result.iterations = nlp->iterations_;
  if (options.derivative_test) {
    result.derivative_ok = result.derivative_report.find(
                               "No errors detected by derivative checker") != std::string::npos;
  }

  // The result: the best iterate Ipopt accepted, or its final point when that is better.
  std::vector<double> best_x = nlp->best_x_;
  double best_q = nlp->best_q_;
  if (!nlp->final_x_.empty()) {
    const double q_final = nlp->Quality(nlp->final_x_.data());
    if (std::isfinite(q_final) && (best_x.empty() || q_final >= best_q)) {
      best_q = q_final;
      best_x = nlp->final_x_;
    }
  }
  if (!best_x.empty() && std::isfinite(best_q) && best_q > result.start_q &&
      options.evaluator == Evaluator::kFast && options.metric == Metric::kL1) {
    std::vector<Contact> contacts;
    for (const PatchContact& c : ToContacts(result.start, best_x.data())) {
      contacts.push_back(
          PatchContactAt(patches, PatchContact{c.patch, patches.ById(c.patch).Clamp(c.uv)}));
    }
    const double reference = GraspQuality(contacts, model, Metric::kL1, Evaluator::kQhull).q;
    if (std::abs(reference - best_q) > 1e-6 * std::max(1.0, std::abs(best_q))) {
      result.overstated_q = best_q;
      best_q = reference;
    }
  }
  if (best_x.empty() || !(best_q >= result.start_q) || !std::isfinite(best_q)) {
    result.contacts = result.start;
    result.q = result.start_q;
  } else {
    result.contacts = ToContacts(result.start, best_x.data());
    result.q = best_q;
  }
  for (PatchContact& c : result.contacts) c.uv = patches.ById(c.patch).Clamp(c.uv);
  result.force_closure = result.q > 0.0;
  result.evaluations = nlp->evaluations_;

  if (options.record_path) {
    const int n = static_cast<int>(start.size());
    result.path.assign(n, {});
    result.path_uv.assign(n, {});
    auto add = [&](const std::vector<PatchContact>& cs) {
      for (int i = 0; i < n; ++i) {
        result.path_uv[i].push_back(cs[i]);
        result.path[i].push_back(PatchContactAt(patches, cs[i]).p);
      }
    };
    add(result.start);
    for (const auto& x : nlp->iterates_) add(ToContacts(result.start, x.data()));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

SmoothEpisodeResult RunSmoothEpisode(const TriangleMesh& mesh, const PatchSet& patches,
                                     const GraspModel& model, const SmoothEpisodeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  SmoothEpisodeResult episode;
  std::vector<std::vector<PatchContact>> starts;
  double start_seconds = 0.0;

  if (!options.assign.empty()) {
    for (int id : options.assign) patches.IndexOf(id);
    for (int r = 0; r < options.planner.restarts; ++r) {
      Rng rng = StreamRng(options.planner.seed, 1000 + static_cast<std::uint64_t>(r));
      std::vector<PatchContact> s;
      for (int id : options.assign) s.push_back({id, patches.ById(id).Sample(rng)});
      starts.push_back(std::move(s));
    }
  } else {
    if (static_cast<int>(mesh.patch_ids().size()) != mesh.num_faces()) {
      throw InputError("the mesh has no patch per face (the patches file lacks \"face_patch\")");
    }
    MeshSurface surface(mesh);
    const PlanResult walker = PlanGrasp(surface, model, options.planner);
    episode.has_walker = true;
    episode.walker_q = walker.q;
    episode.walker_seconds = walker.seconds;
    episode.walker_evaluations = walker.evaluations;
    episode.walker_best_restart = walker.best_restart;
    const auto t0 = std::chrono::steady_clock::now();
    for (const RestartResult& restart : walker.restarts) {
      std::vector<PatchContact> s;
      for (const SurfacePoint& point : restart.start) {
        const int id = mesh.patch_ids()[point.face];
        const Projection pr = ProjectToPatch(patches.ById(id), point.Position(mesh));
        episode.max_projection_distance = std::max(episode.max_projection_distance, pr.distance);
        s.push_back({id, pr.uv});
      }
      starts.push_back(std::move(s));
    }
    start_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // The restarts are independent solves, each from its own start: on any number of threads they
  // give the same results, kept in restart order.
  const auto t1 = std::chrono::steady_clock::now();
  const int count = static_cast<int>(starts.size());
  const int requested = options.planner.threads > 0
                            ? options.planner.threads
                            : static_cast<int>(std::thread::hardware_concurrency());
  episode.restarts.resize(count);
  ParallelFor(count, std::max(1, requested), [&](int r) {
    episode.restarts[r] = OptimizeOnPatches(patches, starts[r], model, options.solver);
  });
  episode.seconds =
      start_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  for (int k = 0; k < count; ++k) {
    const SmoothSolveResult& r = episode.restarts[k];
    episode.evaluations += r.evaluations;
    if (episode.best_restart < 0 || r.q > episode.restarts[episode.best_restart].q) {
      episode.best_restart = k;
    }
  }
  if (episode.best_restart >= 0) {
    const SmoothSolveResult& best = episode.restarts[episode.best_restart];
    episode.contacts = best.contacts;
    episode.initial = best.start;
    episode.q = best.q;
    episode.force_closure = best.force_closure;
  }
  return episode;
}

}  // namespace trigrasp::smooth
