// Ceres Solver's line-search minimizers (L-BFGS, BFGS, nonlinear conjugate gradient, steepest descent) on c3reg's
// problem, as a local polish after a CMA-ES stage (`optimizer: [cmaes, ceres]`). The registration loss has no
// analytic gradient, so the gradient is a finite difference whose 1 + 2n (central) or 1 + n (forward) points are
// scored in one batch call: the framework spreads a batch over the cores, so the 13 renders of a gradient run side
// by side instead of one after another.
//
// Bounds: Ceres' GradientProblem has none, so Ceres minimizes
//   F(x) = f(P(x)) + box_penalty * |x - P(x)|^2,   P = clamping to [-1, 1]^n,
// with the penalty's gradient taken analytically and f(P(x))'s by difference quotients around P(x) that never
// leave the box (zero along a coordinate outside it, where f(P(x)) is flat; one-sided or shortened within a step
// of a face). The objective only ever sees points in the box; past a face F rises, so an optimum beyond it ends
// on it. The result is the best point actually scored (the stencil points included), in the box by construction.
#pragma once

#include <string>
#include <vector>

#include "c3reg/optimizer.h"

namespace c3reg {

struct CeresSettings {
  std::string method = "LBFGS";       // Ceres' LineSearchDirectionType name
  std::string line_search = "WOLFE";  // Ceres' LineSearchType name; Ceres requires WOLFE for LBFGS and BFGS
  int max_iterations = 100;           // Ceres iterations (one accepted line-search step each), >= 1
  long max_evaluations = 1000;        // points scored, >= 1; a gradient batch that would pass it is not scored
  double function_tolerance = 1e-6;   // Ceres': stop when |cost change| <= this * |cost|
  double gradient_tolerance = 1e-10;  // Ceres': stop when max |gradient component| <= this (loss per unit box)
  double parameter_tolerance = 1e-8;  // Ceres': stop when |step| <= this * (|x| + this)
  std::string difference = "central";  // "central" (1 + 2n points, O(step^2) error) or "forward" (1 + n points)
  // Trials per line search (Ceres' max_num_line_search_step_size_iterations). Each WOLFE trial is a whole gradient
  // (13 points). Ceres' 20 is kept: on the test sequence 4 reached the same or a lower loss with about 40 % fewer
  // points, but an optimum on a face then stopped 2e-3 short of it (one-sided quotients there, a hard bracket).
  int max_line_search_trials = 20;
  // Finite-difference step in unit-box units, (0, 1]. Not Ceres' sqrt(machine epsilon): the registration loss
  // comes from rendered, pixel-quantized edges, so below about a pixel of image motion it is a staircase whose
  // difference quotients are noise. A unit of the box is rotation_bound_rad and translation_bound_mm, shrunk by
  // stage_shrink per stage, so the pixels a step moves depend on the stage: 0.1 is 0.5-1.2 px in the last stage
  // of the default config (scale 0.25, focal ~190 px, 0.025 rad, 1.9 mm at 30-50 mm depth). Aim for about 1 px:
  // after the stages test's CMA-ES (focal ~96 px), 0.02 (~0.1 px) lowered the loss < 1/10 as much as 0.2 did.
  double step = 0.1;
  double box_penalty = 10;  // loss per unit-box unit squared past a face, > 0; keeps iterates from running off
};

// The names the `method`, `line_search` and `difference` parameters accept.
const std::vector<std::string>& ceres_methods();
const std::vector<std::string>& ceres_line_searches();
const std::vector<std::string>& ceres_differences();

class CeresOptimizer final : public Optimizer {
 public:
  // Error naming the setting when one is out of range or unknown, and Ceres' own message when Ceres refuses the
  // combination (line_search ARMIJO with method LBFGS or BFGS).
  explicit CeresOptimizer(CeresSettings settings);
  // on_generation is called once per Ceres iteration (generation = iteration, 0 = the start point's gradient,
  // sigma = the iteration's step length in unit-box units). Stop reasons, with Ceres' message in `message`:
  // gradient tolerance -> Converged, function tolerance -> FunctionTolerance, parameter tolerance ->
  // SigmaTolerance, or Stalled when the step was zero (the line search found no decrease), max_iterations ->
  // MaxGenerations, the cap -> MaxEvaluations, a line search failing after the start -> Stalled, a NaN or inf
  // among the start's gradient points -> NonFinite, else Failed. n_nonfinite counts the NaN and inf values.
  OptimizerResult minimize(const BatchObjective& objective, const Eigen::VectorXd& x0,
                           const std::function<void(const GenerationReport&)>& on_generation) override;

 private:
  CeresSettings settings_;
};

}  // namespace c3reg
