// What a registration compares: the features of a keyframe's target, and of a render, in each domain. The one
// place that knows how each domain turns an image into edges, so the objective, the keyframe choice and the
// overlays cannot disagree.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "c3reg/edges.h"
#include "c3reg/loss.h"

namespace c3reg {

// Depth (the paper's method): edges of the estimated depth against edges of rendered depth.
// Colour (the paper's baseline): edges of the grey video frame against edges of a render with Lambertian shading
// and the light at the camera.
// Edges (C3VDv3's registration): a given edge image per frame (a network that predicts edges, not depth) against
// edges of rendered depth, as in the depth domain.
// Only the depth domain's target has depth, so losses that read depth have nothing to read in the other two.
enum class FeatureDomain { Depth, Colour, Edges };
FeatureDomain feature_domain_from_name(const std::string& name);  // "depth" | "colour" | "edges"; Error otherwise
const char* feature_domain_name(FeatureDomain domain);
inline bool target_has_depth(FeatureDomain domain) { return domain == FeatureDomain::Depth; }

// The `needs` features of a target image at a stage's size: depth in mm (Depth), linear grey in [0, 1] (Colour),
// or the 0/1 edge map reduced with INTER_AREA (Edges), as frame_target_image made it at full size.
void compute_target_features(FeatureDomain domain, const cv::Mat& image, const cv::Mat& valid,
                             const EdgeSettings& settings, unsigned needs, KeyframeFeatures* out);

// The `needs` features of a render's image (EdgeObjective::rendered_image): depth in mm (Depth, Edges) or the lit
// intensity (Colour).
void compute_render_features(FeatureDomain domain, const cv::Mat& image, const cv::Mat& valid,
                             const EdgeSettings& settings, unsigned needs, KeyframeFeatures* out);

}  // namespace c3reg
