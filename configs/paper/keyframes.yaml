# The paper's keyframe figure ("Average registration error for 10 synthetic video sequences with increasing number
# of keyframes K"): K = 1..10, registering in the depth domain (the method) and in the colour domain (grey frames
# against Lambertian renders, the paper's baseline), with the proposed loss.
#   c3reg sweep configs/paper/keyframes.yaml --out results/keyframes --data results/sequences
name: keyframes
description: >-
  Registration error against the number of keyframes K (1-10), depth domain vs colour domain, proposed loss,
  10 moderate synthetic sequences of 200 frames with the held-out texture.
sequences:
  synth: {count: 10, frames: 200, trajectory: moderate, texture: heldout, scale: 0.5, first_seed: 101}
set:
  loss: edge_product
  registration.write_overlays: false
  # No registration schedule here: each run uses the one `c3reg synth` wrote for its sequence, with stage
  # scales matched to the image width (169, 338 and 675 px wide for these 675-px sequences; docs/results.md,
  # "Scales, pivot and shrink"), so the sweep changes only what it ablates.
axes:
  registration.domain: [depth, colour]
  keyframes.K: 1..10
# Three registration seeds per sequence, as issue 12's protocol asks: one seed proves nothing.
seeds: [1, 2, 3]
plots:
  - {type: line, x: keyframes.K, series: registration.domain, title: "Error against K", log_y: true}
reference:
  source: >-
    Bobrow et al. 2023, keyframe figure and text: depth domain at K = 5 0.159 deg / 0.321 mm, 60.4 % (rotation)
    and 55.6 % (translation) better than K = 1 (so about 0.40 deg / 0.72 mm there); the colour domain about an
    order of magnitude worse
  cells:
    "depth, 1": [0.40, 0.72]
    "depth, 5": [0.159, 0.321]
quick:
  seeds: [1]
  sequences:
    synth: {count: 1, frames: 30, scale: 0.2}
  axes:
    keyframes.K: [1, 3, 5]
  set:
    registration.scales: [0.25, 0.5]
    optimizer: [{plugin: cmaes, population: 16, sigma0: 0.1, max_generations: 10},
                {plugin: cmaes, population: 8, sigma0: 0.3, max_generations: 6}]
