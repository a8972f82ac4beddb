// The conformance checks catch what they promise to: each deliberately broken component fails with a problem that
// says what is wrong, and its good counterpart passes.
#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "c3reg/conformance.h"
#include "edge_product_loss.h"
#include "pinhole_camera.h"

using Catch::Matchers::Contains;

namespace {

// A "loss" that rewards overlap instead of penalizing it: most at identical inputs.
class NegatedLoss final : public c3reg::Loss {
 public:
  unsigned needs() const override { return c3reg::kNeedBlurredEdges; }
  double cost(const c3reg::KeyframeFeatures& r, const c3reg::KeyframeFeatures& t) const override {
    return -good_.cost(r, t);
  }
  c3reg::EdgeProductLoss good_;
};

// Sums the rendered edges everywhere, also outside the valid pixels.
class MaskBlindLoss final : public c3reg::Loss {
 public:
  unsigned needs() const override { return c3reg::kNeedBlurredEdges; }
  double cost(const c3reg::KeyframeFeatures& r, const c3reg::KeyframeFeatures& t) const override {
    return good_.cost(r, t) + 1e-3 * cv::sum(r.blurred_edges)[0];
  }
  c3reg::EdgeProductLoss good_;
};

// Keeps a running counter in the object: different answers for the same inputs.
class StatefulLoss final : public c3reg::Loss {
 public:
  unsigned needs() const override { return c3reg::kNeedBlurredEdges; }
  double cost(const c3reg::KeyframeFeatures& r, const c3reg::KeyframeFeatures& t) const override {
    return good_.cost(r, t) + 1e-6 * static_cast<double>(++calls_);
  }
  c3reg::EdgeProductLoss good_;
  mutable long calls_ = 0;
};

// Prepares the target, but its prepared cost is not its unprepared one (a shortcut that changed the loss).
struct TargetSum final : c3reg::LossTarget {
  double sum = 0;
};
class InconsistentPreparedLoss final : public c3reg::Loss {
 public:
  unsigned needs() const override { return c3reg::kNeedBlurredEdges; }
  std::shared_ptr<const c3reg::LossTarget> prepare(const c3reg::KeyframeFeatures& t) const override {
    auto p = std::make_shared<TargetSum>();
    p->sum = cv::sum(t.blurred_edges)[0];
    return p;
  }
  double cost(const c3reg::KeyframeFeatures& r, const c3reg::KeyframeFeatures& t,
              const c3reg::LossTarget* prepared) const override {
    return good_.cost(r, t) + 1e-3 * static_cast<const TargetSum&>(*prepared).sum;
  }
  double cost(const c3reg::KeyframeFeatures& r, const c3reg::KeyframeFeatures& t) const override {
    return good_.cost(r, t);
  }
  c3reg::EdgeProductLoss good_;
};

// A pinhole whose projection is off by a tenth of a pixel.
class BiasedCamera final : public c3reg::CameraModel {
 public:
  int width_px() const override { return inner_.width_px(); }
  int height_px() const override { return inner_.height_px(); }
  bool unproject(const Eigen::Vector2d& p, Eigen::Vector3d* ray) const override { return inner_.unproject(p, ray); }
  bool project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override {
    if (!inner_.project(point, pixel)) return false;
    pixel->x() += 0.1;
    return true;
  }
  c3reg::PinholeCamera inner_{64, 48, 50, 50, 31.5, 23.5};
};

// Gives back its start without looking for anything better.
class LazyOptimizer final : public c3reg::Optimizer {
 public:
  c3reg::OptimizerResult minimize(const c3reg::BatchObjective& f, const Eigen::VectorXd& x0,
                                  const std::function<void(const c3reg::GenerationReport&)>&) override {
    c3reg::OptimizerResult r;
    r.best_x = x0;
    r.best_value = f({x0})[0];
    r.evaluations = 1;
    r.stop_reason = c3reg::StopReason::Converged;
    return r;
  }
};

bool any_contains(const std::vector<std::string>& problems, const std::string& text) {
  for (const auto& p : problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("conformance: losses that are not costs, look outside the mask or keep state fail", "[conformance]") {
  CHECK(c3reg::conformance::check_loss(c3reg::EdgeProductLoss()).empty());
  CHECK(any_contains(c3reg::conformance::check_loss(NegatedLoss()), "not least at identical inputs"));
  CHECK(any_contains(c3reg::conformance::check_loss(MaskBlindLoss()), "outside `valid`"));
  CHECK(any_contains(c3reg::conformance::check_loss(StatefulLoss()), "thread-safe and deterministic"));
  CHECK(any_contains(c3reg::conformance::check_loss(InconsistentPreparedLoss()), "must equal cost(r, t, prepare(t))"));
}

TEST_CASE("conformance: a camera whose projection does not invert its rays fails", "[conformance]") {
  CHECK(c3reg::conformance::check_camera(c3reg::PinholeCamera(64, 48, 50, 50, 31.5, 23.5)).empty());
  const auto problems = c3reg::conformance::check_camera(BiasedCamera());
  REQUIRE(problems.size() == 1);
  CHECK_THAT(problems[0], Contains("misses p by up to 0.1 px"));
}

TEST_CASE("conformance: an optimizer that does not optimize fails, CMA-ES passes", "[conformance]") {
  LazyOptimizer lazy;
  CHECK(any_contains(c3reg::conformance::check_optimizer(lazy), "lowers a shifted quadratic only"));
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  const c3reg::ComponentInfo& info = registry.require(c3reg::ComponentKind::Optimizer, "cmaes");
  auto cmaes = registry.create<c3reg::Optimizer>("cmaes", c3reg::default_params(info));
  CHECK(c3reg::conformance::check_optimizer(*cmaes).empty());
}

TEST_CASE("conformance: a declaration without docs or with a default out of its range fails", "[conformance]") {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = "undocumented";
  info.params = {c3reg::ParamSpec::Double("width_px", 10, 0, 100, "px", "")};
  info.params[0].default_value = "250";
  info.create = [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::EdgeProductLoss>();
  };
  const auto problems = c3reg::conformance::check_declaration(info);
  CHECK(any_contains(problems, "has no doc line"));
  CHECK(any_contains(problems, "parameter 'width_px' has no doc line"));
  CHECK(any_contains(problems, "default '250' does not validate"));
  info.params[0].default_value = "10";
  info.kind = c3reg::ComponentKind::Optimizer;  // a loss declared as an optimizer
  CHECK(any_contains(c3reg::conformance::check_declaration(info), "does not implement that interface"));
}
