// The ceres optimizer: L-BFGS and BFGS reach a shifted 6-D quadratic's optimum with one batch per gradient, an
// optimum outside the box ends on its face without a point outside ever being scored, the evaluation cap holds,
// the plugin conforms, bad parameters are refused, and a ceres stage after cmaes lowers the loss cmaes reached.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "c3reg/conformance.h"
#include "c3reg/error.h"
#include "c3reg/plugin.h"
#include "ceres_optimizer.h"
#include "stage_runs.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;

namespace {

// Unequal curvatures, so the method has to find each axis's scale.
const Eigen::VectorXd& curvature() {
  static const Eigen::VectorXd c = (Eigen::VectorXd(6) << 1, 2, 4, 1, 8, 0.5).finished();
  return c;
}

// Records every batch: its size and whether each point lay in the unit box.
struct Recorder {
  explicit Recorder(Eigen::VectorXd optimum_x) : optimum(std::move(optimum_x)) {}
  Eigen::VectorXd optimum;
  long calls = 0;
  std::vector<std::size_t> batch_sizes;
  double farthest_outside = 0;  // max over scored points of max_i |x_i| - 1, <= 0 when all were inside
  double lowest = std::numeric_limits<double>::infinity();  // the best point scored, and its value
  Eigen::VectorXd lowest_x;
  // > 0: the quadratic rounded down to multiples of this plus a ripple of this height, like a rendered loss.
  double stair_height = 0;

  c3reg::BatchObjective objective() {
    return [this](const std::vector<Eigen::VectorXd>& xs) {
      batch_sizes.push_back(xs.size());
      std::vector<double> v;
      for (const auto& x : xs) {
        ++calls;
        farthest_outside = std::max(farthest_outside, x.cwiseAbs().maxCoeff() - 1);
        const Eigen::VectorXd d = x - optimum;
        double value = d.cwiseProduct(curvature()).dot(d);
        if (stair_height > 0) value = stair_height * (std::floor(value / stair_height) + std::sin(50 * x.sum()));
        v.push_back(value);
        if (value < lowest) {
          lowest = value;
          lowest_x = x;
        }
      }
      return v;
    };
  }
};

Eigen::VectorXd inside_optimum() { return (Eigen::VectorXd(6) << 0.3, -0.2, 0.05, -0.45, 0.15, 0.6).finished(); }

}  // namespace

TEST_CASE("ceres: LBFGS and BFGS reach a shifted quadratic's optimum, one batch per gradient", "[ceres][optimizer]") {
  for (const char* method : {"LBFGS", "BFGS"}) {
    INFO(method);
    c3reg::CeresSettings s;
    s.method = method;
    Recorder rec{inside_optimum()};
    std::vector<c3reg::GenerationReport> reports;
    c3reg::CeresOptimizer optimizer(s);
    auto keep = [&](const c3reg::GenerationReport& g) { reports.push_back(g); };
    const c3reg::OptimizerResult r = optimizer.minimize(rec.objective(), Eigen::VectorXd::Zero(6), keep);
    CHECK((r.best_x - rec.optimum).cwiseAbs().maxCoeff() < 1e-4);
    CHECK(r.best_value < 1e-8);
    CHECK(r.evaluations == rec.calls);
    CHECK(r.stop_reason != c3reg::StopReason::Failed);
    CHECK(r.stop_reason != c3reg::StopReason::MaxEvaluations);
    // A central-difference gradient is the point and its 12 neighbours in one call (fewer where the point is on a
    // face: the first trial step here lands on x[4] = 1, and the stencil does not leave the box).
    REQUIRE(!rec.batch_sizes.empty());
    CHECK(rec.batch_sizes.front() == 13);
    for (std::size_t size : rec.batch_sizes) CHECK(size <= 13);
    // One report per Ceres iteration, the last one at the end.
    REQUIRE(!reports.empty());
    CHECK(reports.front().generation == 0);
    CHECK(reports.back().generation == r.generations);
    CHECK(reports.back().evaluations == r.evaluations);
    CHECK(reports.back().best_value == r.best_value);
    for (std::size_t k = 1; k < reports.size(); ++k) {
      CHECK(reports[k].generation == reports[k - 1].generation + 1);
      CHECK(reports[k].best_value <= reports[k - 1].best_value);
    }
    // No randomness: the same run again is the same to the bit.
    Recorder again{inside_optimum()};
    const c3reg::OptimizerResult r2 =
        c3reg::CeresOptimizer(s).minimize(again.objective(), Eigen::VectorXd::Zero(6), {});
    CHECK(r2.best_x == r.best_x);
    CHECK(r2.evaluations == r.evaluations);
  }
}

TEST_CASE("ceres: forward differences cost 1 + 6 points per gradient and land within a step of the optimum",
          "[ceres][optimizer]") {
  c3reg::CeresSettings s;
  s.difference = "forward";
  Recorder rec{inside_optimum()};
  const c3reg::OptimizerResult r = c3reg::CeresOptimizer(s).minimize(rec.objective(), Eigen::VectorXd::Zero(6), {});
  REQUIRE(!rec.batch_sizes.empty());
  CHECK(rec.batch_sizes.front() == 7);
  for (std::size_t size : rec.batch_sizes) CHECK(size <= 7);
  // The forward quotient of c d^2 is off by c * step, so its zero lies step / 2 short of the optimum.
  CHECK((r.best_x - rec.optimum).cwiseAbs().maxCoeff() < s.step);
  CHECK(r.evaluations == rec.calls);
}

TEST_CASE("ceres: an optimum outside the box ends on the box's faces, and no point outside is ever scored",
          "[ceres][optimizer]") {
  for (const char* method : {"LBFGS", "BFGS"}) {
    INFO(method);
    c3reg::CeresSettings s;
    s.method = method;
    // Two coordinates beyond opposite faces; the quadratic is separable, so the box's optimum clamps those two.
    Recorder rec{(Eigen::VectorXd(6) << 1.4, -0.2, 0.05, -1.3, 0.15, 0.6).finished()};
    const c3reg::OptimizerResult r = c3reg::CeresOptimizer(s).minimize(rec.objective(), Eigen::VectorXd::Zero(6), {});
    INFO(c3reg::stop_reason_name(r.stop_reason) << ": " << r.message);
    CHECK(rec.farthest_outside <= 0);
    CHECK(r.best_x.cwiseAbs().maxCoeff() <= 1);
    CHECK(r.best_x[0] == 1.0);
    CHECK(r.best_x[3] == -1.0);
    const Eigen::VectorXd box_optimum = rec.optimum.cwiseMax(-1.0).cwiseMin(1.0);
    CHECK((r.best_x - box_optimum).cwiseAbs().maxCoeff() < 1e-4);
    const Eigen::VectorXd d = r.best_x - rec.optimum;
    CHECK(r.best_value == Approx(d.cwiseProduct(curvature()).dot(d)).epsilon(1e-12));  // f at best_x, no penalty
    CHECK(r.stop_reason != c3reg::StopReason::Failed);
  }
}

TEST_CASE("ceres: on a staircase loss it stops without failing and returns the best point it scored",
          "[ceres][optimizer]") {
  // Treads and a ripple of 1e-3: near the optimum the line search finds no decrease along the quotients' gradient,
  // which is noise, not an error; the best point is the lowest of all scored (stencil points included).
  for (const char* method : {"LBFGS", "NONLINEAR_CONJUGATE_GRADIENT"}) {
    INFO(method);
    c3reg::CeresSettings s;
    s.method = method;
    Recorder rec{inside_optimum()};
    rec.stair_height = 1e-3;
    const c3reg::OptimizerResult r = c3reg::CeresOptimizer(s).minimize(rec.objective(), Eigen::VectorXd::Zero(6), {});
    INFO(c3reg::stop_reason_name(r.stop_reason) << ": " << r.message);
    CHECK(r.stop_reason != c3reg::StopReason::Failed);
    CHECK(r.best_value == rec.lowest);
    CHECK(r.best_x == rec.lowest_x);
    CHECK(r.best_value < 0.01);
  }
}

TEST_CASE("ceres: the evaluation cap holds and is reported as the stop reason", "[ceres][optimizer]") {
  for (long cap : {50L, 200L}) {
    INFO("max_evaluations " << cap);
    c3reg::CeresSettings s;
    s.max_evaluations = cap;
    s.function_tolerance = s.gradient_tolerance = s.parameter_tolerance = 0;  // nothing else may stop it
    s.max_iterations = 1000000;
    // Steepest descent on unequal curvatures converges slowly, so the cap is what stops it.
    s.method = "STEEPEST_DESCENT";
    Recorder rec{inside_optimum()};
    const c3reg::OptimizerResult r = c3reg::CeresOptimizer(s).minimize(rec.objective(), Eigen::VectorXd::Zero(6), {});
    CHECK(rec.calls <= cap);
    CHECK(rec.calls > cap - 13);  // it stopped because the next gradient would not fit, not earlier
    CHECK(r.evaluations == rec.calls);
    CHECK(r.stop_reason == c3reg::StopReason::MaxEvaluations);
    CHECK_THAT(r.message, Contains("max_evaluations = " + std::to_string(cap)));
    const Eigen::VectorXd d = inside_optimum();
    CHECK(r.best_value < d.cwiseProduct(curvature()).dot(d));  // it did improve on the start
  }
  // A cap below one gradient's 13 points scores the start only.
  c3reg::CeresSettings s;
  s.max_evaluations = 5;
  Recorder rec{inside_optimum()};
  const c3reg::OptimizerResult r = c3reg::CeresOptimizer(s).minimize(rec.objective(), Eigen::VectorXd::Zero(6), {});
  CHECK(rec.calls == 1);
  CHECK(r.evaluations == 1);
  CHECK(r.best_x == Eigen::VectorXd::Zero(6));
  CHECK(r.stop_reason == c3reg::StopReason::MaxEvaluations);
}

TEST_CASE("ceres: each of Ceres' stops maps to its own stop reason", "[ceres][optimizer]") {
  // One test at a time switched on (the others at 0, and a cap far away), on the quadratic lifted by 1 so that
  // Ceres' relative function test can hold.
  struct Case {
    const char* what;
    double function_tolerance, gradient_tolerance, parameter_tolerance;
    int max_iterations;
    c3reg::StopReason expected;
  };
  const Case cases[] = {
      {"gradient tolerance", 0, 1e-2, 0, 1000, c3reg::StopReason::Converged},
      {"function tolerance", 1e-4, 0, 0, 1000, c3reg::StopReason::FunctionTolerance},
      {"parameter tolerance", 0, 0, 1e-3, 1000, c3reg::StopReason::SigmaTolerance},
      {"max_iterations", 0, 0, 0, 2, c3reg::StopReason::MaxGenerations},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    c3reg::CeresSettings s;
    s.function_tolerance = c.function_tolerance;
    s.gradient_tolerance = c.gradient_tolerance;
    s.parameter_tolerance = c.parameter_tolerance;
    s.max_iterations = c.max_iterations;
    s.max_evaluations = 1000000;
    Recorder rec{inside_optimum()};
    const c3reg::OptimizerResult r =
        c3reg::CeresOptimizer(s).minimize(c3reg_test::lifted_by_one(rec.objective()), Eigen::VectorXd::Zero(6), {});
    INFO(c3reg::stop_reason_name(r.stop_reason) << ": " << r.message);
    CHECK(r.stop_reason == c.expected);
    if (c.expected == c3reg::StopReason::MaxGenerations) CHECK(r.generations == 2);
  }
}

TEST_CASE("ceres: the plugin passes the optimizer conformance checks with its defaults", "[ceres][conformance]") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  const c3reg::ComponentInfo& info = registry.require(c3reg::ComponentKind::Optimizer, "ceres");
  const std::vector<std::string> problems = c3reg::conformance::check_component(info);
  for (const auto& p : problems) FAIL_CHECK(p);
  CHECK(problems.empty());
  for (const char* method : {"NONLINEAR_CONJUGATE_GRADIENT", "STEEPEST_DESCENT"}) {
    INFO(method);
    c3reg::CeresSettings s;
    s.method = method;
    c3reg::CeresOptimizer optimizer(s);
    CHECK(c3reg::conformance::check_optimizer(optimizer).empty());
  }
}

TEST_CASE("ceres: an unknown method is refused with the nearest name, and ARMIJO with BFGS with Ceres' reason",
          "[ceres][bad_input]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  const std::string out = c3reg_test::scratch_dir("ceres_bad");
  auto run = [&](const std::string& name, const std::string& sets) {
    return c3reg_test::run_c3reg("register " + seq + "/config.yaml --out " + out + "/" + name + " --quiet" +
                                 " --set registration.scales=[0.5] --set optimizer=ceres " + sets);
  };
  const auto unknown = run("unknown", "--set optimizer.method=LBGFS");
  CHECK(unknown.exit_code != 0);
  CHECK_THAT(unknown.output, Contains("LBGFS") && Contains("did you mean 'LBFGS'"));
  const auto step = run("step", "--set optimizer.step=0");
  CHECK(step.exit_code != 0);
  CHECK_THAT(step.output, Contains("optimizer.step"));
  // Ceres' own rule, found when the config is resolved (each stage's optimizer is made once then): before any
  // data is loaded, so the registration's first line never appears.
  const auto armijo = run("armijo", "--set optimizer.method=BFGS --set optimizer.line_search=ARMIJO");
  CHECK(armijo.exit_code != 0);
  CHECK_THAT(armijo.output, Contains("line_search ARMIJO") && Contains("WOLFE") && Contains("'optimizer'"));
  CHECK_THAT(armijo.output, !Contains("c3reg register:"));
  c3reg::CeresSettings s;
  s.method = "LBFGS";
  s.line_search = "ARMIJO";
  CHECK_THROWS_WITH(c3reg::CeresOptimizer(s), Contains("refused by Ceres") && Contains("WOLFE"));
  s.method = "NONLINEAR_CONJUGATE_GRADIENT";  // Ceres allows ARMIJO here
  CHECK_NOTHROW(c3reg::CeresOptimizer(s));
  c3reg::CeresSettings bad_step;
  bad_step.step = -1;
  CHECK_THROWS_WITH(c3reg::CeresOptimizer(bad_step), Contains("ceres.step = -1"));
}

TEST_CASE("stages: a ceres stage after CMA-ES lowers the loss CMA-ES alone reached", "[ceres][optimizer]") {
  // The same first stage in both runs (same seed, same scale, deterministic), then a ceres stage at that scale
  // from the first stage's result in the second.
  const std::string out = c3reg_test::scratch_dir("ceres_stages");
  // tol_sigma as these runs were measured with, before stage_schedule.h gave stage 1 its 0.01.
  const std::string cmaes = "{plugin: cmaes, population: 16, max_generations: 15, tol_sigma: 1e-4}";
  auto run = [&](const std::string& name, const std::string& scales, const std::string& optimizer) {
    return c3reg_test::register_small_sequence(out, name, scales, optimizer);
  };
  const YAML::Node one = run("one", "[0.5]", cmaes);
  const YAML::Node two = run("two", "[0.5, 0.5]", "[" + cmaes + ", {plugin: ceres, max_evaluations: 150}]");
  REQUIRE(two["stages"].size() == 2);
  CHECK(two["stages"][0]["best_loss"].as<double>() == one["stages"][0]["best_loss"].as<double>());
  CHECK(two["stages"][1]["optimizer"].as<std::string>() == "ceres");
  CHECK(two["stages"][1]["evaluations"].as<long>() > 0);
  // The cap holds per run of the optimizer: a stage that ends at a face re-runs about its result with a budget of
  // its own (`recentres` of them).
  CHECK(two["stages"][1]["evaluations"].as<long>() <= 150 * (1 + two["stages"][1]["recentres"].as<long>()));
  CHECK(two["loss_final"].as<double>() < one["loss_final"].as<double>());
}
