// Keyframes chosen for what their edges can tell the registration, not at a fixed interval. The loss only sees a
// keyframe through its edges: a frame looking down a smooth lumen has a ring that says nothing about the roll about
// the viewing axis, a frame facing a wall has almost no edges at all. So each candidate frame gets the information
// its target edges carry about a small in-plane motion of the image (shift in x and y, roll about the image centre,
// zoom), and the keyframes are the D-optimal set: one per window of the sequence (which keeps the views spread over
// the trajectory, as the paper's interval does), chosen so the determinant of their summed information is largest.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace c3reg {

// 4 x 4 information of an edge image about the in-plane motion (tx, ty in px; roll, zoom scaled by the image's half
// diagonal, so that all four read as pixels of displacement at the image's corner): the sum over valid pixels of
// J Jᵀ, J = ∂image/∂motion = (gx, gy, -gx·y + gy·x, gx·x + gy·y) with (x, y) about the image centre. `edges` is
// CV_32F (the blurred edges the loss compares), `valid` CV_8U (non-zero counts; empty = every pixel).
Eigen::Matrix4d edge_information(const cv::Mat& edges, const cv::Mat& valid);

struct KeyframeSelection {
  std::vector<int> frames;          // ascending, one per window
  std::vector<int> candidates;      // every frame that was scored
  double log_det_information = 0;   // of the chosen frames' summed information
};

// K frames of [0, num_frames): the sequence is cut into K equal windows, each offers up to candidates_per_window
// frames spread evenly over its central three quarters (so that neighbouring keyframes are never next to each
// other), and one per window is chosen to maximize log det of the summed information: each window starts at its
// own most informative frame, then windows are revisited in turn, each taking the candidate that raises the set's
// log det most, until none changes. information(frame) is called once per candidate. Error when K < 1 or a window
// would be empty (K > num_frames).
KeyframeSelection select_keyframes_by_information(int num_frames, int K, int candidates_per_window,
                                                  const std::function<Eigen::Matrix4d(int frame)>& information);

}  // namespace c3reg
