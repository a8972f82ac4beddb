// The registration's verdict (see the header): each finding names what to look at, in degrees, mm and pixels.
#include "c3reg/quality/verdict.h"

#include <cmath>

#include "c3reg/error.h"
#include "c3reg/optimizer.h"

namespace c3reg {

std::string faces_text(const TransformParams& x_unit, double fraction) {
  std::string out;
  const std::vector<bool> at_face = coordinates_at_face(x_unit, fraction);
  for (int i = 0; i < 6; ++i)
    if (at_face[i]) {
      if (!out.empty()) out += ", ";
      out += std::string(transform_param_name(i)) + (x_unit[i] > 0 ? "+" : "-");
    }
  return out;
}

Verdict judge_registration(const std::vector<StageOutcome>& stages, const UncertaintyEstimate* u,
                           const FrameScores* frame_scores, double loss_initial, double loss_final,
                           const RegistrationSettings& registration, const QualitySettings& quality) {
  Verdict v;
  auto add = [&](const std::string& kind, const std::string& text) { v.findings.push_back({kind, text}); };
  for (const auto& s : stages) {
    const std::string faces = faces_text(s.best_unit, registration.face_fraction);
    if (!faces.empty())
      add("at_face", "stage " + std::to_string(s.stage) + " ended at a face of its search box (" + faces + ")" +
                         (s.recentres > 0 ? " after " + std::to_string(s.recentres) + " recentred re-runs" : "") +
                         ": the minimum may lie outside it; check T_initial, or widen registration.*_bound_*");
    if (std::min(s.width_px, s.height_px) < quality.min_stage_image_px)
      add("small_image", "stage " + std::to_string(s.stage) + " ran on " + std::to_string(s.width_px) + "x" +
                             std::to_string(s.height_px) + " px (scale " + number_text(s.scale) +
                             "), too small to hold the edges; raise its registration.scales entry");
  }
  if (!stages.empty() && (stages.back().stop_reason == stop_reason_name(StopReason::MaxGenerations) ||
                          stages.back().stop_reason == stop_reason_name(StopReason::MaxEvaluations)))
    add("budget", "the last stage stopped on its budget (" + stages.back().stop_reason +
                      "), not on a tolerance: it may not have converged");
  if (!(loss_final < loss_initial))
    add("worse_than_start", "the final loss (" + number_text(loss_final, 6) + ") is not below the initial one (" +
                                number_text(loss_initial, 6) + "): the search found nothing better than the start");
  if (u) {
    if (!u->positive_definite) {
      add("not_at_minimum", "the loss's curvature at the result is not positive definite: the result is not at a "
                            "minimum of the loss, or some direction is not constrained at all");
    } else {
      std::string weak;
      for (int i = 0; i < 6; ++i) {
        const double three_sigma = 3 * transform_param_display(i, u->sigma[i]);
        const double limit = i < 3 ? quality.max_rotation_3sigma_deg : quality.max_translation_3sigma_mm;
        if (three_sigma > limit)
          weak += (weak.empty() ? "" : ", ") + std::string(transform_param_name(i)) + " (3σ " + number_text(three_sigma, 3) +
                  (i < 3 ? " deg)" : " mm)");
      }
      const double roll_3sigma_deg = 3 * u->roll_sigma_rad * 180 / M_PI;
      if (roll_3sigma_deg > quality.max_rotation_3sigma_deg)
        weak += (weak.empty() ? "" : ", ") + std::string("roll about the viewing axis (3σ ") + number_text(roll_3sigma_deg, 3) + " deg)";
      if (!weak.empty()) add("weakly_constrained", "weakly constrained: " + weak);
      // The local quadratic's own minimum far from the result: the search stopped short of it.
      double worst = 0;
      for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(u->newton_step[i]) / std::max(u->sigma[i], 1e-12));
      if (worst > 3)
        add("stopped_short", "the loss's local minimum lies " + number_text(worst, 3) +
                                 " standard deviations from the result: the last stage stopped before reaching it");
    }
  }
  if (frame_scores && frame_scores->in_verdict && frame_scores->suspect_count() > 0) {
    std::string list;
    int shown = 0;
    for (std::size_t i = 0; i < frame_scores->frames.size() && shown < 8; ++i)
      if (frame_scores->suspect[i]) list += (shown++ ? ", " : "") + std::to_string(frame_scores->frames[i]);
    if (frame_scores->suspect_count() > shown) list += ", ...";
    add("suspect_frames", std::to_string(frame_scores->suspect_count()) + " of " +
                              std::to_string(frame_scores->frames.size()) +
                              " frames' own loss would move their camera by more than " +
                              number_text(frame_scores->tolerance_deg) + " deg or " +
                              number_text(frame_scores->tolerance_mm) + " mm (frames " + list +
                              "; shifts in frame_scores.csv): their pose or their target disagrees with the model");
  }
  v.status = v.findings.empty() ? "converged" : "check";
  return v;
}

}  // namespace c3reg
