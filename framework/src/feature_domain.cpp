// Each domain's features of targets and renders (see feature_domain.h).
#include "c3reg/feature_domain.h"

#include "c3reg/error.h"

namespace c3reg {

FeatureDomain feature_domain_from_name(const std::string& name) {
  if (name == "depth") return FeatureDomain::Depth;
  if (name == "colour") return FeatureDomain::Colour;
  if (name == "edges") return FeatureDomain::Edges;
  fail("unknown feature domain '" + name + "': expected depth, colour or edges");
}

const char* feature_domain_name(FeatureDomain domain) {
  switch (domain) {
    case FeatureDomain::Depth: return "depth";
    case FeatureDomain::Colour: return "colour";
    case FeatureDomain::Edges: return "edges";
  }
  return "?";
}

void compute_target_features(FeatureDomain domain, const cv::Mat& image, const cv::Mat& valid,
                             const EdgeSettings& settings, unsigned needs, KeyframeFeatures* out) {
  switch (domain) {
    case FeatureDomain::Depth: return compute_edge_features(image, valid, settings, needs | kNeedDepth, out);
    case FeatureDomain::Colour: return compute_intensity_edge_features(image, valid, settings, needs, out);
    case FeatureDomain::Edges: return compute_edge_map_features(image, valid, settings, needs, out);
  }
}

void compute_render_features(FeatureDomain domain, const cv::Mat& image, const cv::Mat& valid,
                             const EdgeSettings& settings, unsigned needs, KeyframeFeatures* out) {
  if (domain == FeatureDomain::Colour) return compute_intensity_edge_features(image, valid, settings, needs, out);
  compute_edge_features(image, valid, settings, needs | kNeedDepth, out);
}

}  // namespace c3reg
