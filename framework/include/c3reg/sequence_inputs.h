// Inputs every job reads from a sequence the same way: the scope's mask and the number of video frames.
#pragma once

#include <opencv2/core.hpp>

#include "c3reg/run_config.h"

namespace c3reg {

// The sequence's mask as CV_8U 0/255 (non-zero = usable image), or an empty Mat when the sequence has none.
// Error naming the file when it is missing, unreadable or not width x height.
cv::Mat load_sequence_mask(const SequenceSettings& sequence, int width_px, int height_px);

// sequence.num_frames when set, else the number of consecutive RGB frames from frame 0 (Error naming the first
// frame's path when there is none).
int sequence_frame_count(const SequenceSettings& sequence);

}  // namespace c3reg
