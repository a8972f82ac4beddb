// edge_chamfer: a loss plugin written outside c3reg. The symmetric chamfer distance between the rendered and the
// target depth edges, each distance truncated at max_distance_px, divided by it:
//   cost = ½ (mean over rendered edge pixels of min(d_target, τ) + mean over target edge pixels of min(d_rendered, τ)) / τ
// where d_X is the distance (px) to the nearest edge pixel of X. It is 0 for identical edges and 1 when either
// image has no edge. Unlike the blurred-edge losses it grows linearly with a misalignment up to τ pixels.
#include <opencv2/imgproc.hpp>

#include "c3reg/loss.h"
#include "c3reg/plugin.h"

namespace {

class EdgeChamferLoss final : public c3reg::Loss {
 public:
  explicit EdgeChamferLoss(double max_distance_px) : tau_px_(max_distance_px) {}

  unsigned needs() const override { return c3reg::kNeedEdges; }

  // No state is written: safe to call from every thread of a population at once.
  double cost(const c3reg::KeyframeFeatures& rendered, const c3reg::KeyframeFeatures& target) const override {
    const cv::Mat rendered_edges = edges_inside(rendered.edges, target.valid);
    const cv::Mat target_edges = edges_inside(target.edges, target.valid);
    const double to_target = mean_distance(rendered_edges, target_edges);
    const double to_rendered = mean_distance(target_edges, rendered_edges);
    return 0.5 * (to_target + to_rendered) / tau_px_;
  }

 private:
  // Edge pixels that count: inside the valid region (a render's edges outside it are not looked at).
  static cv::Mat edges_inside(const cv::Mat& edges, const cv::Mat& valid) {
    cv::Mat out = (edges != 0) & (valid != 0);
    return out;
  }

  // Mean over the pixels of `from` of the truncated distance to the nearest pixel of `to`; τ when either is empty.
  double mean_distance(const cv::Mat& from, const cv::Mat& to) const {
    if (cv::countNonZero(from) == 0 || cv::countNonZero(to) == 0) return tau_px_;
    cv::Mat distance;
    cv::distanceTransform(to == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);  // 0 on `to`'s pixels
    cv::min(distance, tau_px_, distance);
    return cv::mean(distance, from)[0];
  }

  double tau_px_;
};

void register_components(c3reg::Registry& registry) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = "edge_chamfer";
  info.doc = "symmetric chamfer distance of the binary edges, truncated at max_distance_px and divided by it: "
             "0.5 (mean_r min(d_t, tau) + mean_t min(d_r, tau)) / tau; 0 = identical, 1 = no edges";
  info.params = {c3reg::ParamSpec::Double("max_distance_px", 10, 0.5, 1000, "px",
                                          "distances are truncated here (the loss's reach)")};
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<EdgeChamferLoss>(p.get_double("max_distance_px"));
  };
  registry.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("edge_chamfer", register_components)
