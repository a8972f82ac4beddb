// The NLopt adapter's algorithm: the C API (exceptions cannot cross it), bounds = the unit box, the best point kept
// by us as well as by NLopt so a forced or failed stop still returns it.
#include "nlopt_optimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {

namespace {

bool needs_subsidiary_or_constraints(const std::string& name) {
  return name.find("AUGLAG") != std::string::npos || name.find("MLSL") != std::string::npos;
}

struct Run {
  const BatchObjective* objective;
  const std::function<void(const GenerationReport&)>* on_generation;
  int report_every;
  long evaluations = 0;
  long nonfinite = 0;  // NaN or inf values: NLopt ranks them as it may, but a run that scored no other has no result
  double best_value = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x{};
  double window_sum = 0;
  std::exception_ptr error{};
  nlopt_opt opt = nullptr;
};

double evaluate(unsigned n, const double* x, double* gradient, void* data) {
  auto* run = static_cast<Run*>(data);
  if (gradient) std::fill(gradient, gradient + n, 0.0);  // never asked for: the algorithms are derivative-free
  try {
    const Eigen::VectorXd point = Eigen::Map<const Eigen::VectorXd>(x, n);
    const double value = (*run->objective)({point}).at(0);
    ++run->evaluations;
    if (!std::isfinite(value)) ++run->nonfinite;
    run->window_sum += value;
    if (value < run->best_value) {
      run->best_value = value;
      run->best_x = point;
    }
    if (*run->on_generation && run->evaluations % run->report_every == 0) {
      GenerationReport report;
      report.generation = static_cast<int>(run->evaluations / run->report_every);
      report.evaluations = run->evaluations;
      report.best_value = run->best_value;
      report.mean_value = run->window_sum / run->report_every;
      report.best_x = run->best_x;
      run->window_sum = 0;
      (*run->on_generation)(report);
    }
    return value;
  } catch (...) {
    run->error = std::current_exception();
    nlopt_force_stop(run->opt);
    return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

std::vector<std::string> nlopt_derivative_free_algorithms() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* name = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (!name) continue;
    const std::string s = name;
    if ((s.rfind("LN_", 0) == 0 || s.rfind("GN_", 0) == 0) && !needs_subsidiary_or_constraints(s)) names.push_back(s);
  }
  return names;
}

NloptOptimizer::NloptOptimizer(NloptSettings settings) : settings_(std::move(settings)) {
  const auto names = nlopt_derivative_free_algorithms();
  if (std::find(names.begin(), names.end(), settings_.algorithm) == names.end())
    fail("nlopt: '" + settings_.algorithm + "' is not one of NLopt's derivative-free algorithms without a subsidiary "
         "optimizer");
  algorithm_ = static_cast<int>(nlopt_algorithm_from_string(settings_.algorithm.c_str()));
  if (settings_.report_every < 1) settings_.report_every = 1;
}

OptimizerResult NloptOptimizer::minimize(const BatchObjective& objective, const Eigen::VectorXd& x0,
                                         const std::function<void(const GenerationReport&)>& on_generation) {
  const unsigned n = static_cast<unsigned>(x0.size());
  Run run{&objective, &on_generation, settings_.report_every};
  run.best_x = x0;
  nlopt_opt opt = nlopt_create(static_cast<nlopt_algorithm>(algorithm_), n);
  if (!opt) fail("nlopt: cannot create " + settings_.algorithm + " for " + std::to_string(n) + " dimensions");
  run.opt = opt;
  const std::vector<double> lower(n, -1.0), upper(n, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, &evaluate, &run);
  nlopt_set_maxeval(opt, static_cast<int>(std::min<long>(settings_.max_evaluations, 2000000000L)));
  if (settings_.xtol_rel > 0) nlopt_set_xtol_rel(opt, settings_.xtol_rel);
  if (settings_.ftol_rel > 0) nlopt_set_ftol_rel(opt, settings_.ftol_rel);
  const std::vector<double> step(n, settings_.initial_step);
  nlopt_set_initial_step(opt, step.data());
  if (settings_.population > 0) nlopt_set_population(opt, static_cast<unsigned>(settings_.population));
  nlopt_srand(settings_.seed);  // NLopt's generator is global: runs are repeatable, not concurrent

  std::vector<double> x(x0.data(), x0.data() + n);
  for (double& v : x) v = std::clamp(v, -1.0, 1.0);
  double value = 0;
  const nlopt_result code = nlopt_optimize(opt, x.data(), &value);
  const char* nlopt_message = nlopt_get_errmsg(opt);
  const std::string detail = nlopt_message ? nlopt_message : "";
  nlopt_destroy(opt);
  if (run.error) std::rethrow_exception(run.error);
  // NLopt checks its arguments only when it runs: the bounds, x0 and steps are ours, so what it refuses is a setting
  // (a population below n + 1 for CRS), which is the config's error, not a stop of the search.
  if (code == NLOPT_INVALID_ARGS)
    fail("nlopt: " + settings_.algorithm + " refused its settings for " + std::to_string(n) + " dimensions" +
         (detail.empty() ? "" : ": " + detail));

  OptimizerResult result;
  result.best_x = run.best_x;
  result.best_value = run.best_value;
  result.evaluations = run.evaluations;
  result.n_nonfinite = run.nonfinite;
  result.generations = static_cast<int>(run.evaluations / settings_.report_every);
  switch (code) {
    case NLOPT_MAXEVAL_REACHED: result.stop_reason = StopReason::MaxEvaluations; break;
    case NLOPT_XTOL_REACHED: result.stop_reason = StopReason::SigmaTolerance; break;
    case NLOPT_FTOL_REACHED: result.stop_reason = StopReason::FunctionTolerance; break;
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED: result.stop_reason = StopReason::Converged; break;
    case NLOPT_ROUNDOFF_LIMITED: result.stop_reason = StopReason::Stalled; break;
    default: result.stop_reason = StopReason::Failed; break;
  }
  // NLopt stops a run of NaN or inf values on its tolerances or the cap as if it had converged; with no finite
  // value scored, best_x is the start and nothing was found.
  if (run.evaluations > 0 && run.nonfinite == run.evaluations) result.stop_reason = StopReason::NonFinite;
  result.message = settings_.algorithm + ": NLopt result " + std::to_string(static_cast<int>(code)) +
                   (detail.empty() ? "" : " (" + detail + ")");
  return result;
}

}  // namespace c3reg
