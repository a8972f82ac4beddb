// The ceres optimizer's algorithm: the clamped, penalized objective and its batched finite-difference gradient (a
// ceres::FirstOrderFunction), the evaluation cap, one report per Ceres iteration, and Ceres' termination mapped to
// a StopReason. The best point is kept by us, over every point scored, so a capped or failed stop still returns
// it. Exceptions never cross Ceres' frames: they are kept and rethrown once Solve has returned.
#include "ceres_optimizer.h"

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {

namespace {

bool is_one_of(const std::string& name, const std::vector<std::string>& names) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

Eigen::VectorXd clamped_to_box(const Eigen::VectorXd& x) { return x.cwiseMax(-1.0).cwiseMin(1.0); }

// What the function Ceres calls and the per-iteration callback share.
struct Run {
  const BatchObjective* objective = nullptr;
  const std::function<void(const GenerationReport&)>* on_generation = nullptr;
  const CeresSettings* settings = nullptr;
  long stencil_size = 0;  // points of one gradient evaluation
  long evaluations = 0;
  long nonfinite = 0;  // NaN or inf values scored
  double best_value = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  double window_sum = 0;  // finite values scored since the last report, for its mean_value
  long window_count = 0;
  int last_reported_iteration = -1;
  bool cap_reached = false;
  std::exception_ptr error;

  // Scores points that lie in the box, in one batch; keeps the best finite one.
  std::vector<double> score(const std::vector<Eigen::VectorXd>& points) {
    const std::vector<double> values = (*objective)(points);
    if (values.size() != points.size())
      fail("ceres: the objective returned " + std::to_string(values.size()) + " values for " +
           std::to_string(points.size()) + " points");
    evaluations += static_cast<long>(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (!std::isfinite(values[k])) {  // ranks worst, never becomes the best
        ++nonfinite;
        continue;
      }
      window_sum += values[k];
      ++window_count;
      if (values[k] < best_value) {
        best_value = values[k];
        best_x = points[k];
      }
    }
    return values;
  }

  void report(int iteration, double step_norm) {
    last_reported_iteration = iteration;
    if (!*on_generation) return;
    GenerationReport r;
    r.generation = iteration;
    r.evaluations = evaluations;
    r.best_value = best_value;
    r.mean_value = window_count > 0 ? window_sum / static_cast<double>(window_count) : best_value;
    r.sigma = step_norm;
    r.best_x = best_x;
    window_sum = 0;
    window_count = 0;
    (*on_generation)(r);
  }
};

// F(x) = f(P(x)) + box_penalty |x - P(x)|^2 (see ceres_optimizer.h) and its gradient: the penalty's analytically,
// f(P(x))'s by difference quotients around P(x), all points in one batch. Along a coordinate outside the box
// f(P(x)) is constant, so its quotient is 0 and costs no point; within a step of a face the stencil stops at the
// face (a one-sided or shortened quotient). The quotients are thus of the function whose values Ceres gets: a
// stencil straddling the face would mix f's slope inside with F's rise outside, and the line search, finding no
// decrease along such a gradient, stops on the spot.
class PenalizedDifferenceFunction final : public ceres::FirstOrderFunction {
 public:
  PenalizedDifferenceFunction(Run* run, int n) : run_(run), n_(n) {}
  int NumParameters() const override { return n_; }

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    // After a refused batch the iteration in progress cannot finish: refuse the line search's retries quickly.
    if (run_->error || run_->cap_reached) return false;
    try {
      const CeresSettings& s = *run_->settings;
      const bool central = s.difference == "central";
      const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters, n_);
      const Eigen::VectorXd centre = clamped_to_box(x);
      std::vector<Eigen::VectorXd> points{centre};
      struct Quotient {
        int upper = 0, lower = 0;  // indices into points (0 = the centre)
        double spacing = 0;        // unit-box units between them
      };
      std::vector<Quotient> quotients(n_);
      if (gradient) {
        auto add_point = [&](int i, double xi) {
          if (xi == centre[i]) return 0;
          points.push_back(centre);
          points.back()[i] = xi;
          return static_cast<int>(points.size()) - 1;
        };
        for (int i = 0; i < n_; ++i) {
          if (std::abs(x[i]) > 1) continue;  // f(P(x)) is flat along i
          double upper = 0, lower = 0;
          if (central) {
            upper = std::min(x[i] + s.step, 1.0);
            lower = std::max(x[i] - s.step, -1.0);
          } else if (x[i] + s.step <= 1) {
            upper = x[i] + s.step;
            lower = x[i];
          } else {  // backward at the upper face (step <= 1 keeps it in the box)
            upper = x[i];
            lower = x[i] - s.step;
          }
          quotients[i] = {add_point(i, upper), add_point(i, lower), upper - lower};
        }
      }
      if (run_->evaluations + static_cast<long>(points.size()) > s.max_evaluations) {
        run_->cap_reached = true;
        return false;
      }
      const std::vector<double> f = run_->score(points);
      for (double v : f)
        if (!std::isfinite(v)) return false;  // Ceres shortens the step and tries again
      const Eigen::VectorXd outside = x - centre;
      *cost = f[0] + s.box_penalty * outside.squaredNorm();
      if (gradient) {
        for (int i = 0; i < n_; ++i) {
          const Quotient& q = quotients[i];
          const double slope = q.spacing > 0 ? (f[q.upper] - f[q.lower]) / q.spacing : 0.0;
          gradient[i] = slope + 2 * s.box_penalty * outside[i];
        }
      }
      return true;
    } catch (...) {
      run_->error = std::current_exception();
      return false;
    }
  }

 private:
  Run* run_;
  int n_;
};

// Reports each iteration and stops, at an iteration's end, once the rest of the budget cannot pay for a gradient
// (every accepted step needs one).
class ReportAndCap final : public ceres::IterationCallback {
 public:
  explicit ReportAndCap(Run* run) : run_(run) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (run_->error) return ceres::SOLVER_ABORT;
    try {
      run_->report(summary.iteration, summary.step_norm);
    } catch (...) {
      run_->error = std::current_exception();
      return ceres::SOLVER_ABORT;
    }
    if (run_->settings->max_evaluations - run_->evaluations < run_->stencil_size) {
      run_->cap_reached = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  Run* run_;
};

ceres::GradientProblemSolver::Options solver_options(const CeresSettings& s) {
  ceres::GradientProblemSolver::Options o;
  ceres::StringToLineSearchDirectionType(s.method, &o.line_search_direction_type);
  ceres::StringToLineSearchType(s.line_search, &o.line_search_type);
  // Armijo needs only values at its trial points, but Ceres' default cubic fit asks for their gradients too: 2n
  // more points each. The quadratic fit needs values only.
  if (o.line_search_type == ceres::ARMIJO) o.line_search_interpolation_type = ceres::QUADRATIC;
  o.max_num_line_search_step_size_iterations = s.max_line_search_trials;
  o.max_num_iterations = s.max_iterations;
  o.function_tolerance = s.function_tolerance;
  o.gradient_tolerance = s.gradient_tolerance;
  o.parameter_tolerance = s.parameter_tolerance;
  o.logging_type = ceres::SILENT;  // progress goes through on_generation, not glog
  o.minimizer_progress_to_stdout = false;
  return o;
}

StopReason stop_reason(const ceres::GradientProblemSolver::Summary& summary, const Run& run) {
  if (run.cap_reached) return StopReason::MaxEvaluations;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
      // Ceres has one CONVERGENCE for its three tests; its message says which one held.
      if (summary.message.rfind("Function tolerance", 0) == 0) return StopReason::FunctionTolerance;
      if (summary.message.rfind("Parameter tolerance", 0) == 0)  // a zero step: the line search found no decrease
        return summary.iterations.back().step_norm == 0 ? StopReason::Stalled : StopReason::SigmaTolerance;
      return StopReason::Converged;  // gradient tolerance
    case ceres::NO_CONVERGENCE: return StopReason::MaxGenerations;  // max_iterations (no time limit is set)
    case ceres::USER_SUCCESS: return StopReason::MaxEvaluations;    // only our cap stops it so
    case ceres::FAILURE:
      // Past the start's gradient, Ceres fails when a line search finds no step that satisfies its conditions:
      // on a rendered loss that is noise, not an error, and the best point is as good as any (nlopt's
      // ROUNDOFF_LIMITED is reported the same way).
      if (!summary.iterations.empty()) return StopReason::Stalled;
      // At the start, Ceres fails only when our function refused the start's gradient: a NaN or inf among its
      // points (an exception is rethrown before this).
      return run.nonfinite > 0 ? StopReason::NonFinite : StopReason::Failed;
    default: return StopReason::Failed;
  }
}

}  // namespace

const std::vector<std::string>& ceres_methods() {
  static const std::vector<std::string> names = {"LBFGS", "BFGS", "NONLINEAR_CONJUGATE_GRADIENT", "STEEPEST_DESCENT"};
  return names;
}

const std::vector<std::string>& ceres_line_searches() {
  static const std::vector<std::string> names = {"WOLFE", "ARMIJO"};
  return names;
}

const std::vector<std::string>& ceres_differences() {
  static const std::vector<std::string> names = {"central", "forward"};
  return names;
}

CeresOptimizer::CeresOptimizer(CeresSettings settings) : settings_(std::move(settings)) {
  const CeresSettings& s = settings_;
  if (!is_one_of(s.method, ceres_methods()))
    fail("ceres.method = '" + s.method + "': not one of Ceres' line-search directions");
  if (!is_one_of(s.line_search, ceres_line_searches()))
    fail("ceres.line_search = '" + s.line_search + "': must be WOLFE or ARMIJO");
  if (!is_one_of(s.difference, ceres_differences()))
    fail("ceres.difference = '" + s.difference + "': must be central or forward");
  if (s.max_iterations < 1) fail("ceres.max_iterations = " + std::to_string(s.max_iterations) + ": must be >= 1");
  if (s.max_line_search_trials < 1)
    fail("ceres.max_line_search_trials = " + std::to_string(s.max_line_search_trials) + ": must be >= 1");
  if (s.max_evaluations < 1) fail("ceres.max_evaluations = " + std::to_string(s.max_evaluations) + ": must be >= 1");
  if (!(s.step > 0 && s.step <= 1)) fail("ceres.step = " + number_text(s.step) + ": must be in (0, 1]");
  if (!(s.box_penalty > 0 && std::isfinite(s.box_penalty)))
    fail("ceres.box_penalty = " + number_text(s.box_penalty) + ": must be > 0 and finite");
  std::string why;
  if (!solver_options(s).IsValid(&why))
    fail("ceres: method " + s.method + " with line_search " + s.line_search + " is refused by Ceres: " + why);
}

OptimizerResult CeresOptimizer::minimize(const BatchObjective& objective, const Eigen::VectorXd& x0,
                                         const std::function<void(const GenerationReport&)>& on_generation) {
  const int n = static_cast<int>(x0.size());
  if (n < 1) fail("ceres: x0 is empty; the dimension comes from x0");
  if (!objective) fail("ceres: no objective");
  if (!x0.allFinite()) fail("ceres: x0 is not finite");
  Run run;
  run.objective = &objective;
  run.on_generation = &on_generation;
  run.settings = &settings_;
  run.stencil_size = 1 + (settings_.difference == "central" ? 2 : 1) * n;
  run.best_x = clamped_to_box(x0);

  OptimizerResult result;
  if (settings_.max_evaluations < run.stencil_size) {
    // Not even one gradient fits: score the start, so the result is still a point that was scored.
    run.score({run.best_x});
    result.best_x = run.best_x;
    result.best_value = run.best_value;
    result.evaluations = run.evaluations;
    result.n_nonfinite = run.nonfinite;
    result.stop_reason = StopReason::MaxEvaluations;
    result.message = "max_evaluations = " + std::to_string(settings_.max_evaluations) +
                     " cannot pay for one gradient (" + std::to_string(run.stencil_size) +
                     " points); only the start was scored";
    return result;
  }

  ceres::GradientProblem problem(new PenalizedDifferenceFunction(&run, n));  // takes ownership
  ReportAndCap callback(&run);
  ceres::GradientProblemSolver::Options options = solver_options(settings_);
  options.callbacks.push_back(&callback);
  std::vector<double> x(x0.data(), x0.data() + n);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, x.data(), &summary);
  if (run.error) std::rethrow_exception(run.error);
  // Ceres runs the callbacks at the start of each iteration, so the one it stopped after has not been reported.
  if (!summary.iterations.empty() && summary.iterations.back().iteration > run.last_reported_iteration)
    run.report(summary.iterations.back().iteration, summary.iterations.back().step_norm);

  result.best_x = run.best_x;
  result.best_value = run.best_value;
  result.evaluations = run.evaluations;
  result.generations = summary.iterations.empty() ? 0 : summary.iterations.back().iteration;
  result.n_nonfinite = run.nonfinite;
  result.stop_reason = stop_reason(summary, run);
  result.message = settings_.method + "/" + settings_.line_search + ": " +
                   (run.cap_reached ? "max_evaluations = " + std::to_string(settings_.max_evaluations) +
                                          " would be passed by the next batch; Ceres: "
                                    : "Ceres: ") +
                   summary.message;
  return result;
}

}  // namespace c3reg
