// Adapter: registers the `nlopt` optimizer (any derivative-free NLopt algorithm by its name, over the unit box).
#include "c3reg/plugin.h"
#include "nlopt_optimizer.h"

namespace {

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Optimizer;
  info.name = "nlopt";
  info.doc = "NLopt's derivative-free algorithms by name (LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA, LN_PRAXIS, "
             "GN_CRS2_LM, GN_ISRES, GN_ESCH, GN_DIRECT_L, ...) with the unit box [-1, 1]^n as bounds, one point "
             "per objective call; a local polish after cmaes, or a global search of its own.";
  info.params = {
      ParamSpec::Choice("algorithm", "LN_BOBYQA", c3reg::nlopt_derivative_free_algorithms(),
                        "NLopt's name of the algorithm"),
      ParamSpec::Int("max_evaluations", 2000, 1, 2000000000L, "stop after this many points were scored"),
      ParamSpec::Double("xtol_rel", 1e-4, 0, 1, "", "stop when x moves by less than this, relatively (0 = off)"),
      ParamSpec::Double("ftol_rel", 1e-9, 0, 1, "", "stop when the loss changes by less than this, relatively (0 = off)"),
      ParamSpec::Double("initial_step", 0.05, 1e-9, 2, "unit box", "first step of the local algorithms"),
      ParamSpec::Int("seed", 1, 0, 1000000000000000L, "seed of the stochastic algorithms (CRS, ISRES, ESCH, ...)"),
      ParamSpec::Int("population", 0, 0, 1000000, "population of CRS, ISRES and ESCH (0 = NLopt's default)"),
      ParamSpec::Int("report_every", 20, 1, 1000000, "evaluations per progress line"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    c3reg::NloptSettings s;
    s.algorithm = p.get_string("algorithm");
    s.max_evaluations = p.get_int("max_evaluations");
    s.xtol_rel = p.get_double("xtol_rel");
    s.ftol_rel = p.get_double("ftol_rel");
    s.initial_step = p.get_double("initial_step");
    s.seed = static_cast<uint64_t>(p.get_int("seed"));
    s.population = static_cast<int>(p.get_int("population"));
    s.report_every = static_cast<int>(p.get_int("report_every"));
    return std::make_unique<c3reg::NloptOptimizer>(s);
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("nlopt", register_all)
