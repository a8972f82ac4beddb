// Procedural solid mucosa texture for the synthetic frames (see colon_texture in c3reg/synth/phantom.h).
#include <algorithm>
#include <cmath>

#include "c3reg/error.h"
#include "c3reg/synth/phantom.h"
#include "noise.h"

namespace c3reg::synth {
namespace {

struct TextureStyle {
  const char* name;
  uint64_t seed;
  Eigen::Vector3d mucosa, vessel, blotch;  // linear RGB
  double shading_scale_mm, vessel_scale_mm, vessel_width, blotch_scale_mm, blotch_cover;
};

// "heldout" differs from the others in every field, so a model that only saw a-c meets a new appearance.
const TextureStyle kStyles[] = {
    {"mucosa_a", 11, {0.70, 0.22, 0.17}, {0.30, 0.04, 0.05}, {0.80, 0.45, 0.30}, 25, 12, 0.04, 18, 0.25},
    {"mucosa_b", 23, {0.76, 0.32, 0.20}, {0.38, 0.07, 0.06}, {0.85, 0.55, 0.35}, 35, 16, 0.035, 12, 0.35},
    {"mucosa_c", 37, {0.78, 0.40, 0.36}, {0.42, 0.10, 0.12}, {0.70, 0.30, 0.28}, 18, 9, 0.05, 25, 0.20},
    {"heldout", 53, {0.60, 0.19, 0.22}, {0.24, 0.03, 0.09}, {0.88, 0.62, 0.45}, 30, 14, 0.045, 15, 0.30},
};

}  // namespace

const std::vector<std::string>& colon_texture_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& s : kStyles) n.emplace_back(s.name);
    return n;
  }();
  return names;
}

Eigen::Vector3f colon_texture(const Eigen::Vector3f& p_model_mm, const std::string& texture_name) {
  const TextureStyle* style = nullptr;
  for (const auto& s : kStyles)
    if (texture_name == s.name) style = &s;
  if (!style) {
    std::string valid;
    for (const auto& n : colon_texture_names()) valid += (valid.empty() ? "" : ", ") + n;
    fail("unknown colon texture '" + texture_name + "': valid names are " + valid);
  }
  const Eigen::Vector3d p = p_model_mm.cast<double>();
  const double shade = 1.0 + 0.18 * fbm(p / style->shading_scale_mm, 3, style->seed);
  Eigen::Vector3d rgb = style->mucosa * shade;

  const double blotch = fbm(p / style->blotch_scale_mm, 3, style->seed + 1);
  const double blotch_weight = 0.45 * smoothstep(0.45 - style->blotch_cover, 0.6 - style->blotch_cover, blotch);
  rgb = (1 - blotch_weight) * rgb + blotch_weight * style->blotch;

  // Vessels are the zero-crossing curves of single-octave noise (several octaves summed break them into
  // specks); warping the domain makes them meander and branch. Big ones, plus finer capillaries.
  const Eigen::Vector3d warp(fbm(p / 9.0, 2, style->seed + 4), fbm(p / 9.0, 2, style->seed + 5),
                             fbm(p / 9.0, 2, style->seed + 6));
  const double big = ridged(p / style->vessel_scale_mm + 0.8 * warp, 1, style->seed + 2);
  const double fine = ridged(p / (0.4 * style->vessel_scale_mm) + 1.5 * warp, 1, style->seed + 3);
  const double vessel_weight =
      std::max(0.8 * smoothstep(1.0 - 2.0 * style->vessel_width, 1.0 - 0.8 * style->vessel_width, big),
               0.4 * smoothstep(1.0 - 1.5 * style->vessel_width, 1.0 - 0.6 * style->vessel_width, fine));
  rgb = (1 - vessel_weight) * rgb + vessel_weight * style->vessel;
  return rgb.cwiseMax(0.0).cwiseMin(1.0).cast<float>();
}

}  // namespace c3reg::synth
