# The paper's Table 3 ("Effect of loss functions on registration accuracy"): the nine input/loss rows, each on the
# same 10 synthetic sequences of 200 frames, same seeds and same perturbed starts, K = 5.
#   c3reg sweep configs/paper/table3_losses.yaml --out results/table3 --data results/sequences
#   c3reg sweep configs/paper/table3_losses.yaml --quick --out results/table3-quick     (minutes; what the tests run)
# Sequences are made on first use (c3reg synth set makes the same ones) at half resolution (675 x 540), the
# paper's 1350 x 1080 halved to fit 2 cores; docs/results.md gives the measured time of a run and of the sweeps.
name: table3_losses
description: >-
  Table 3 of Bobrow et al. 2023: depth-domain losses (L1, L2, NCC, GC of rendered against target depth) and
  edge-domain losses (L1, L2, DICE, NCC and the proposed product of blurred edges), K = 5, moderate trajectories,
  held-out texture.
sequences:
  synth: {count: 10, frames: 200, trajectory: moderate, texture: heldout, scale: 0.5, first_seed: 101}
set:
  keyframes.K: 5
  registration.write_overlays: false
  # No registration schedule here: each run uses the one `c3reg synth` wrote for its sequence, with stage
  # scales matched to the image width (169, 338 and 675 px wide for these 675-px sequences; docs/results.md,
  # "Scales, pivot and shrink"), so the sweep changes only what it ablates.
axes:
  loss: [depth_l1, depth_l2, depth_ncc, depth_gc, edge_l1, edge_l2, edge_dice, edge_ncc, edge_product]
# Three registration seeds per sequence, as issue 12's protocol asks: one seed proves nothing.
seeds: [1, 2, 3]
plots:
  - {type: bar, x: loss, title: "Table 3: error per loss", log_y: true}
reference:
  source: "Bobrow et al. 2023, Table 3 (10 synthetic sequences of 200 frames, K = 5, GPU implementation)"
  cells:
    depth_l1: [8.008, 14.941]
    depth_l2: [8.729, 16.109]
    depth_ncc: [2.904, 6.014]
    depth_gc: [0.558, 0.843]
    edge_l1: [0.466, 0.654]
    edge_l2: [0.417, 0.750]
    edge_dice: [0.374, 0.756]
    edge_ncc: [0.450, 0.681]
    edge_product: [0.159, 0.321]
# --quick: one small sequence, and a cheaper search; it checks that every row runs, not what the paper measured.
quick:
  seeds: [1]
  sequences:
    synth: {count: 1, frames: 30, scale: 0.2}
  set:
    registration.scales: [0.25, 0.5]
    optimizer: [{plugin: cmaes, population: 16, sigma0: 0.1, max_generations: 10},
                {plugin: cmaes, population: 8, sigma0: 0.3, max_generations: 6}]
