# The paper's trajectory experiment: 10 sequences each of simple (linear translation), moderate (helical
# translation) and complex (helical with pitch and yaw) camera paths, K = 5, proposed loss.
#   c3reg sweep configs/paper/trajectories.yaml --out results/trajectories --data results/sequences
name: trajectories
description: >-
  Registration error per trajectory type (simple, moderate, complex), K = 5, proposed loss, 10 synthetic
  sequences of 200 frames per type with the held-out texture.
sequences:
  synth: {count: 10, frames: 200, trajectory: moderate, texture: heldout, scale: 0.5, first_seed: 101}
set:
  keyframes.K: 5
  loss: edge_product
  registration.write_overlays: false
  # No registration schedule here: each run uses the one `c3reg synth` wrote for its sequence, with stage
  # scales matched to the image width (169, 338 and 675 px wide for these 675-px sequences; docs/results.md,
  # "Scales, pivot and shrink"), so the sweep changes only what it ablates.
axes:
  synth.trajectory: [simple, moderate, complex]
# Three registration seeds per sequence, as issue 12's protocol asks: one seed proves nothing.
seeds: [1, 2, 3]
plots:
  - {type: bar, x: synth.trajectory, title: "Error per trajectory type"}
reference:
  source: "Bobrow et al. 2023, section Evaluation with synthetic data (10 sequences per type)"
  cells:
    simple: [0.117, 0.150]
    moderate: [0.063, 0.070]
    complex: [0.070, 0.089]
quick:
  seeds: [1]
  sequences:
    synth: {count: 1, frames: 30, scale: 0.2}
  set:
    registration.scales: [0.25, 0.5]
    optimizer: [{plugin: cmaes, population: 16, sigma0: 0.1, max_generations: 10},
                {plugin: cmaes, population: 8, sigma0: 0.3, max_generations: 6}]
