# Template for registering your own recording with `c3reg register THIS.yaml`. Every key is shown with its default
# unless marked; `c3reg plugins` documents each. Relative paths are relative to this file's folder.
sequence:
  mesh: model.obj              # phantom mesh, Wavefront OBJ in mm
  rgb_folder: rgb              # video frames, one image file each, named by rgb_pattern
  rgb_pattern: "%04d.png"
  # video: recording.mp4       # not a default: the frames as one video file (mp4, avi, mkv) in place of
                               # rgb_folder and rgb_pattern (give one or the other); frame_rate_hz and num_frames
                               # then come from the file (a frame_rate_hz given must agree with it within 0.1 %)
  mask: mask.png               # scope mask, non-zero = image ("" = every pixel)
  edges_folder: edges          # registration.domain edges only: predicted edge images (C3VDv3's edges/), one per
  edges_pattern: "%04d.png"    # frame, of the frames' size, 8- or 16-bit; a pixel is an edge from edges_threshold
  edges_threshold: 0.5         # of the type's full scale
  pose_log: pose.txt           # robot log: time,16 values column-major (s, mm); or 16 values, a line per frame
  pose_log_order: column_major # or row_major, the order the authors' PoseLog.cpp reads
  frame_rate_hz: 30
  pose_start_time_s: 0         # pose-log time of frame 0 (the video/log synchronization offset)
  num_frames: 0                # 0 = count the files in rgb_folder (or the video's frames)
  # Hand-eye calibration, 4x4 row-major (mm): B_i = B_cal X^-1 A_cal^-1 A_i X (the paper's equation 2).
  X: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  A_cal: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  B_cal: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  # T_initial, the manual alignment: X-Y-Z Euler angles (rad, R = Rz Ry Rx) and translation (mm), as C3VD's
  # modelTransform.
  initial_transform: [0, 0, 0, 0, 0, 0]
keyframes:
  K: 5                         # the paper's choice
  interval: 0                  # δ in frames; 0 = num_frames / K
  first: -1                    # -1 = δ / 2
  select: interval             # interval: every δ-th frame (the paper); edges: per window of num_frames / K, the
                               # frames whose target edges together best constrain shift, roll and zoom
  candidates_per_window: 8     # select: edges: frames scored per window
edges:
  sigma_px: 3.0                # Gaussian blur of the binary Canny edges, in each stage's own pixels
  canny_low: 0.04              # thresholds on the per-pixel derivative of log depth
  canny_high: 0.10
  aperture: 3
  log_depth: true
  max_depth_mm: 100
  border_erosion_px: 4
  intensity_canny_low: 0.35    # colour domain only: thresholds on the per-pixel derivative of log intensity
  intensity_canny_high: 0.70
registration:
  rotation_bound_rad: 0.1      # ± about T_initial (the paper)
  translation_bound_mm: 7.5
  scales: [0.125, 0.25, 0.5]   # one optimizer stage each, coarse to fine: stage images ~170, 340, 675 px wide
  stage_shrink: 0.25           # each later stage searches a quarter of the bounds about the last result
  candidates: 1                # >1: each later stage starts from this many distinct best points of the one before
  pivot: cameras               # rotations turn about the keyframe cameras (cameras) or the surface they see (seen)
  simplify_px: 0               # >0: each stage renders a simplified mesh whose surfaces move by at most this many stage px
  write_overlays: true
  domain: depth                # depth (estimated vs rendered depth, the paper), colour (grey frames vs Lambertian
                               # renders) or edges (predicted edge images vs rendered depth's edges, C3VDv3)
  face_fraction: 0.95          # a stage result beyond this fraction of a bound ended at a face of its box
  face_recentres: 2            # such a stage is run again about its result, with the same bounds, up to this often
quality:                       # the quality report in result.yaml (README: "The quality report")
  uncertainty: true            # per-parameter sigma at the result
  uncertainty_tiles: 4         # jackknife blocks: 4 x 4 tiles per keyframe
  uncertainty_step: 0.5        # curvature step, as a fraction of the last stage's bounds
  edge_error_px: 0             # the resolution term: a systematic edge error of this many finest-stage pixels;
                               # 0 = the loss's calibrated value (edge_product 0.2, depth_gc 0.1; others 0.2)
  frame_scores: true           # every frame scored at the result (frame_scores.csv, .png)
  frame_loss: auto             # auto = depth_gc in the depth domain (whose per-frame minimum stays at the truth),
                               # the registration's loss in the colour and edges domains; or a loss's name
  frame_scale: 0.25
  frame_stride: 1
  frame_tolerance_deg: 0.5     # a frame is suspect when its own loss would turn its camera by more than this,
  frame_tolerance_mm: 0.5      # or shift it by more than this (frame_scores.csv has each frame's shifts)
  max_rotation_3sigma_deg: 0.5 # the verdict calls a parameter weakly constrained above these
  max_translation_3sigma_mm: 0.5
  min_stage_image_px: 48       # the verdict names a stage image smaller than this on its short side
camera:                        # the Olympus CF-HQ190L (configs/cameras/olympus_cf_hq190l.yaml explains the values)
  plugin: omni
  width_px: 1350
  height_px: 1080
  cx: 678.544839263292
  cy: 542.975887548343
  a0: 769.243600037458
  a2: -8.12770624150226e-4
  a3: 6.25674244578925e-7
  a4: -1.1966218214428e-9
  c: 0.999986882249990
  d: 0.00288273829525059
  e: -0.00296316513429569
  stretch_convention: paper
renderer: embree               # or raster: the same image, drawn triangle by triangle (faster on meshes of ~1e4-1e5 triangles; slower at coarse stages on meshes of ~4e5)
depth_estimator:               # network depth written to depth/NNNN.png in C3VD's 16-bit encoding
  plugin: files
  folder: depth
loss: edge_product             # the paper's proposed loss (or edge_ncc, edge_l1, edge_l2, edge_dice, depth_l1, depth_l2, depth_ncc, depth_gc)
                               # depth_gc was far more accurate on synthetic GAN-like depth, the paper's edge product on a real network's (docs/results.md): try both
optimizer:                     # one per scale, the default schedule (stage_schedule.h); the first is the paper's CMA-ES
  - {plugin: cmaes, population: 100, sigma0: 0.1, tol_sigma: 0.01}
  - {plugin: cmaes, population: 24, sigma0: 0.3, tol_sigma: 0.005}
  - {plugin: cmaes, population: 12, sigma0: 0.3, tol_sigma: 0.005}   # or {plugin: ceres} / {plugin: nlopt, algorithm: LN_BOBYQA}
seed: 1
threads: 0                     # 0 = all cores
plugin_paths: []
