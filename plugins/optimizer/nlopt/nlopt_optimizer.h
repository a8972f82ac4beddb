// NLopt's derivative-free algorithms (local LN_* and global GN_*) on c3reg's problem: the unit box [-1, 1]^n as the
// bounds (the same scaling cmaes gets), one objective call per point. A stage of its own, or the local polish
// after a CMA-ES stage ("global, then local" is `optimizer: [cmaes, nlopt]`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "c3reg/optimizer.h"

namespace c3reg {

struct NloptSettings {
  std::string algorithm = "LN_BOBYQA";  // NLopt's name, e.g. LN_BOBYQA, LN_SBPLX, GN_CRS2_LM
  long max_evaluations = 2000;
  double xtol_rel = 1e-4;      // relative change of x (0 = off)
  double ftol_rel = 1e-9;      // relative change of the loss (0 = off)
  double initial_step = 0.05;  // unit-box units; the first steps of local methods
  uint64_t seed = 1;           // for the stochastic ones (CRS, ISRES, ESCH, DIRECT_L_RAND)
  int population = 0;          // for CRS, ISRES, ESCH (0 = NLopt's default)
  int report_every = 20;       // evaluations per progress report
};

// The derivative-free algorithms this build of NLopt has, except those that need a subsidiary optimizer or
// constraints (AUGLAG, MLSL): the names the `algorithm` parameter accepts.
std::vector<std::string> nlopt_derivative_free_algorithms();

class NloptOptimizer final : public Optimizer {
 public:
  // Error when the algorithm is unknown to NLopt or not derivative-free.
  explicit NloptOptimizer(NloptSettings settings);
  // Stop reasons: NLopt's MAXEVAL -> MaxEvaluations, XTOL -> SigmaTolerance, FTOL -> FunctionTolerance, SUCCESS ->
  // Converged, ROUNDOFF_LIMITED -> Stalled, any stop after only NaN or inf values -> NonFinite, else Failed. Error
  // when NLopt refuses the settings (INVALID_ARGS) or the objective throws (rethrown).
  OptimizerResult minimize(const BatchObjective& objective, const Eigen::VectorXd& x0,
                           const std::function<void(const GenerationReport&)>& on_generation) override;

 private:
  NloptSettings settings_;
  int algorithm_ = 0;  // nlopt_algorithm
};

}  // namespace c3reg
