// The stop reasons of the nlopt and ceres optimizers, made through the plugin interface (the registry and the
// declared parameters, as a config makes them): each outcome each library reaches on a small analytic objective
// maps to its own StopReason. A run that scored only NaN or inf is NonFinite, whatever the library says, and a
// setting the library refuses is an Error, not a stop.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "c3reg/error.h"
#include "c3reg/optimizer.h"
#include "c3reg/plugin.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;

namespace {

std::unique_ptr<c3reg::Optimizer> made(const std::string& plugin, const std::string& params_yaml) {
  const c3reg::Registry& registry = c3reg_test::test_registry();
  const c3reg::ComponentInfo& info = registry.require(c3reg::ComponentKind::Optimizer, plugin);
  return registry.create<c3reg::Optimizer>(plugin, c3reg::default_params(info, YAML::Load(params_yaml)));
}

using Loss = std::function<double(const Eigen::VectorXd&)>;

// 1 + a quadratic with unequal curvatures about a point inside the unit box: lifted by 1 so that relative function
// tolerances can hold.
double bowl(const Eigen::VectorXd& x) {
  const Eigen::VectorXd optimum = (Eigen::VectorXd(6) << 0.31, -0.22, 0.05, -0.47, 0.18, 0.6).finished();
  const Eigen::VectorXd d = x - optimum;
  return 1 + d.cwiseProduct((Eigen::VectorXd(6) << 1, 2, 4, 1, 8, 0.5).finished()).dot(d);
}

// The bowl rounded down to treads of 1e-3 plus a ripple of that height: a rendered loss's staircase, where a local
// method runs out of steps that lower it.
double staircase(const Eigen::VectorXd& x) { return 1e-3 * (std::floor(bowl(x) / 1e-3) + std::sin(50 * x.sum())); }

double nan_everywhere(const Eigen::VectorXd&) { return std::numeric_limits<double>::quiet_NaN(); }

struct Outcome {
  const char* what;
  const char* plugin;
  std::string params;
  Loss loss;
  c3reg::StopReason expected;
};

void check_outcomes(const std::vector<Outcome>& outcomes) {
  for (const Outcome& o : outcomes) {
    INFO(o.plugin << " " << o.params << ": " << o.what);
    long calls = 0, nonfinite = 0;
    const c3reg::BatchObjective objective = [&](const std::vector<Eigen::VectorXd>& xs) {
      std::vector<double> values;
      for (const auto& x : xs) {
        values.push_back(o.loss(x));
        ++calls;
        nonfinite += !std::isfinite(values.back());
      }
      return values;
    };
    const c3reg::OptimizerResult r = made(o.plugin, o.params)->minimize(objective, Eigen::VectorXd::Zero(6), {});
    INFO("stopped with " << c3reg::stop_reason_name(r.stop_reason) << ": " << r.message);
    CHECK(r.stop_reason == o.expected);
    CHECK(r.evaluations == calls);
    CHECK(r.n_nonfinite == nonfinite);
    if (o.expected != c3reg::StopReason::NonFinite) CHECK(std::isfinite(r.best_value));
  }
}

}  // namespace

TEST_CASE("stop reasons: each of NLopt's outcomes maps to its own, through the plugin", "[nlopt][optimizer]") {
  check_outcomes({
      {"the cap (NLOPT_MAXEVAL_REACHED)", "nlopt",
       "{algorithm: LN_NELDERMEAD, max_evaluations: 50, xtol_rel: 0, ftol_rel: 0}", bowl,
       c3reg::StopReason::MaxEvaluations},
      {"xtol_rel (NLOPT_XTOL_REACHED)", "nlopt", "{xtol_rel: 1e-4, ftol_rel: 0, max_evaluations: 100000}", bowl,
       c3reg::StopReason::SigmaTolerance},
      {"ftol_rel (NLOPT_FTOL_REACHED)", "nlopt", "{xtol_rel: 0, ftol_rel: 1e-6, max_evaluations: 100000}", bowl,
       c3reg::StopReason::FunctionTolerance},
      {"NEWUOA's own convergence (NLOPT_SUCCESS)", "nlopt", "{algorithm: LN_NEWUOA_BOUND}", bowl,
       c3reg::StopReason::Converged},
      {"no tolerance, a staircase (NLOPT_ROUNDOFF_LIMITED)", "nlopt",
       "{xtol_rel: 0, ftol_rel: 0, max_evaluations: 100000}", staircase, c3reg::StopReason::Stalled},
      // NLopt ends a run of NaN on xtol (BOBYQA, COBYLA) or on the cap (SBPLX, CRS2) as if it had found something.
      {"NaN everywhere, BOBYQA", "nlopt", "{}", nan_everywhere, c3reg::StopReason::NonFinite},
      {"NaN everywhere, SBPLX", "nlopt", "{algorithm: LN_SBPLX, max_evaluations: 300}", nan_everywhere,
       c3reg::StopReason::NonFinite},
      {"inf everywhere, COBYLA", "nlopt", "{algorithm: LN_COBYLA}",
       [](const Eigen::VectorXd&) { return std::numeric_limits<double>::infinity(); }, c3reg::StopReason::NonFinite},
  });
}

TEST_CASE("stop reasons: each of Ceres' outcomes maps to its own, through the plugin", "[ceres][optimizer]") {
  const std::string none = "function_tolerance: 0, gradient_tolerance: 0, parameter_tolerance: 0";
  check_outcomes({
      {"the cap, checked by the iteration callback", "ceres",
       ("{method: STEEPEST_DESCENT, max_evaluations: 200, max_iterations: 1000000, " + none + "}"), bowl,
       c3reg::StopReason::MaxEvaluations},
      {"a cap below one gradient: the start alone", "ceres", "{max_evaluations: 5}", bowl,
       c3reg::StopReason::MaxEvaluations},
      {"max_iterations (NO_CONVERGENCE)", "ceres", ("{max_iterations: 2, max_evaluations: 100000, " + none + "}"), bowl,
       c3reg::StopReason::MaxGenerations},
      {"gradient tolerance", "ceres",
       "{function_tolerance: 0, gradient_tolerance: 1e-2, parameter_tolerance: 0, max_evaluations: 100000}", bowl,
       c3reg::StopReason::Converged},
      {"function tolerance", "ceres",
       "{function_tolerance: 1e-4, gradient_tolerance: 0, parameter_tolerance: 0, max_evaluations: 100000}", bowl,
       c3reg::StopReason::FunctionTolerance},
      {"parameter tolerance, a short step", "ceres",
       "{function_tolerance: 0, gradient_tolerance: 0, parameter_tolerance: 1e-3, max_evaluations: 100000}", bowl,
       c3reg::StopReason::SigmaTolerance},
      {"parameter tolerance, a zero step on a staircase", "ceres", "{}", staircase, c3reg::StopReason::Stalled},
      {"a line search that finds no step after the start (FAILURE)", "ceres",
       "{method: STEEPEST_DESCENT, line_search: ARMIJO, max_line_search_trials: 1}", staircase,
       c3reg::StopReason::Stalled},
      {"NaN everywhere: the start's gradient is refused (FAILURE)", "ceres", "{}", nan_everywhere,
       c3reg::StopReason::NonFinite},
      {"NaN at one point of the start's gradient", "ceres", "{}",
       [](const Eigen::VectorXd& x) { return x[0] > 0.05 ? std::numeric_limits<double>::quiet_NaN() : bowl(x); },
       c3reg::StopReason::NonFinite},
  });
}

TEST_CASE("stop reasons: a setting NLopt refuses is an Error naming it, an objective's Error comes through",
          "[nlopt][ceres][optimizer][bad_input]") {
  // CRS2 needs a population of at least n + 1: NLopt says so only when it runs (NLOPT_INVALID_ARGS), once reported
  // as a "failed" stage that had scored nothing.
  CHECK_THROWS_WITH(
      made("nlopt", "{algorithm: GN_CRS2_LM, population: 2}")
          ->minimize([](const std::vector<Eigen::VectorXd>& xs) { return std::vector<double>(xs.size(), 1.0); },
                     Eigen::VectorXd::Zero(6), {}),
      Contains("nlopt: GN_CRS2_LM refused its settings for 6 dimensions") &&
          Contains("population 2 should be >= dimension + 1 = 7"));
  // NLOPT_FORCED_STOP and Ceres' abort: the objective's own Error, not a stop reason.
  const c3reg::BatchObjective failing = [](const std::vector<Eigen::VectorXd>&) -> std::vector<double> {
    c3reg::fail("render: out of memory");
  };
  for (const char* plugin : {"nlopt", "ceres"}) {
    INFO(plugin);
    CHECK_THROWS_WITH(made(plugin, "{}")->minimize(failing, Eigen::VectorXd::Zero(6), {}), "render: out of memory");
  }
}
