// Adapter: registers the `ceres` optimizer (Ceres Solver's line-search minimizers with a batched finite-difference
// gradient, kept in the unit box; see ceres_optimizer.h).
#include "c3reg/plugin.h"
#include "ceres_optimizer.h"

namespace {

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Optimizer;
  info.name = "ceres";
  info.doc = "Ceres Solver's line-search minimizers (L-BFGS, BFGS, nonlinear CG, steepest descent) with a "
             "finite-difference gradient scored as one batch (1 + 12 points central, 1 + 6 forward), kept in the "
             "unit box by clamping plus a quadratic penalty outside it; a local polish after cmaes.";
  const c3reg::CeresSettings d;
  info.params = {
      ParamSpec::Choice("method", d.method, c3reg::ceres_methods(), "Ceres' line-search direction"),
      ParamSpec::Choice("line_search", d.line_search, c3reg::ceres_line_searches(),
                        "Ceres' line search; LBFGS and BFGS need WOLFE (Ceres refuses ARMIJO with them)"),
      ParamSpec::Int("max_iterations", d.max_iterations, 1, 100000000, "stop after this many Ceres iterations"),
      ParamSpec::Int("max_line_search_trials", d.max_line_search_trials, 1, 1000,
                     "trial steps per line search; each WOLFE trial costs a whole gradient"),
      ParamSpec::Int("max_evaluations", d.max_evaluations, 1, 1000000000000000L,
                     "stop before a batch would score more points than this in all"),
      ParamSpec::Double("function_tolerance", d.function_tolerance, 0, 1, "",
                        "stop when an iteration changes the loss by less than this, relatively (0 = off)"),
      ParamSpec::Double("gradient_tolerance", d.gradient_tolerance, 0, 1e300, "loss per unit box",
                        "stop when every gradient component is below this (0 = off)"),
      ParamSpec::Double("parameter_tolerance", d.parameter_tolerance, 0, 1, "",
                        "stop when a step is shorter than this relative to |x| (0 = off)"),
      ParamSpec::Choice("difference", d.difference, c3reg::ceres_differences(),
                        "finite differences: central (2n + 1 points per gradient) or forward (n + 1, biased)"),
      ParamSpec::Double("step", d.step, 1e-9, 1, "unit box",
                        "finite-difference step; aim for about 1 px of image motion, below which the rendered loss "
                        "is a staircase (0.1 = 0.5-1.2 px in the default config's last stage)"),
      ParamSpec::Double("box_penalty", d.box_penalty, 1e-12, 1e12, "loss per unit box squared",
                        "weight of the quadratic penalty on a point's distance outside the box"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    c3reg::CeresSettings s;
    s.method = p.get_string("method");
    s.line_search = p.get_string("line_search");
    s.max_iterations = static_cast<int>(p.get_int("max_iterations"));
    s.max_line_search_trials = static_cast<int>(p.get_int("max_line_search_trials"));
    s.max_evaluations = p.get_int("max_evaluations");
    s.function_tolerance = p.get_double("function_tolerance");
    s.gradient_tolerance = p.get_double("gradient_tolerance");
    s.parameter_tolerance = p.get_double("parameter_tolerance");
    s.difference = p.get_string("difference");
    s.step = p.get_double("step");
    s.box_penalty = p.get_double("box_penalty");
    return std::make_unique<c3reg::CeresOptimizer>(s);
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("ceres", register_all)
