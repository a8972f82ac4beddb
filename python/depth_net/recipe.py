"""The data recipe of c3reg's depth network: which meshes, textures and camera paths make the training pairs, and
which are held out. One place, so that the training, the evaluation and the docs name the same split.

Held out from training, at two levels (issue 14's floors are measured on these):
- texture "heldout" (every field of its style differs from mucosa_a-c, framework/src/synth/texture.cpp), on the
  training phantoms but along new camera paths: the "held-out texture" test;
- phantom seed 299 and the CT ascending colon, which training never sees, with texture "heldout": the
  "unseen mesh" test.
"""

TRAIN_TEXTURES = ["mucosa_a", "mucosa_b", "mucosa_c"]
TEST_TEXTURE = "heldout"
TRAIN_PHANTOM_SEEDS = [201, 202, 203, 204, 205, 206]
UNSEEN_PHANTOM_SEED = 299
PHANTOM_LENGTH_MM = 300  # long enough for a 78 mm path with 115 mm of margin and view ahead
TRAJECTORIES = ["simple", "moderate", "complex"]
SPECULAR = [0.3, 0.6, 1.0]  # highlight strengths cycled over the training sequences

# Frames: synthesized at half size (675x540, the size the registrations of docs/results.md run at), 10 Hz at
# 20 mm/s so that 40 frames span about 80 mm of lumen rather than 8 mm of near-duplicates.
SCALE = 0.5
FPS = 10
SPEED_MM_S = 20
TRAIN_FRAMES = 40
TEST_FRAMES = 20


def sequences(ct_dir):
    """Every sequence of the recipe: dicts with name, split, mesh (a phantom seed or a CT file), centerline,
    texture, trajectory, specular, seed and frames."""
    out = []
    k = 0
    for seed in TRAIN_PHANTOM_SEEDS:
        for t, texture in enumerate(TRAIN_TEXTURES):
            out.append(dict(name=f"train-ph{seed}-{texture}", split="train", phantom=seed, texture=texture,
                            trajectory=TRAJECTORIES[(seed + t) % 3], specular=SPECULAR[k % 3], seed=1000 + k,
                            frames=TRAIN_FRAMES))
            k += 1
    for rep in range(2):
        for t, texture in enumerate(TRAIN_TEXTURES):
            out.append(dict(name=f"train-transverse-{texture}-{rep}", split="train",
                            mesh=f"{ct_dir}/transverse.obj", centerline=f"{ct_dir}/transverse_centerline.txt",
                            texture=texture, trajectory=TRAJECTORIES[(rep + t) % 3], specular=SPECULAR[k % 3],
                            seed=1000 + k, frames=TRAIN_FRAMES))
            k += 1
    for seed in TRAIN_PHANTOM_SEEDS[:3]:
        out.append(dict(name=f"test-texture-ph{seed}", split="heldout_texture", phantom=seed, texture=TEST_TEXTURE,
                        trajectory=TRAJECTORIES[seed % 3], specular=0.6, seed=2000 + seed, frames=TEST_FRAMES))
    out.append(dict(name=f"test-mesh-ph{UNSEEN_PHANTOM_SEED}", split="unseen_mesh", phantom=UNSEEN_PHANTOM_SEED,
                    texture=TEST_TEXTURE, trajectory="moderate", specular=0.6, seed=2999, frames=TEST_FRAMES))
    out.append(dict(name="test-mesh-ascending", split="unseen_mesh", mesh=f"{ct_dir}/ascending.obj",
                    texture=TEST_TEXTURE, trajectory="moderate", specular=0.6, seed=2998, frames=TEST_FRAMES))
    return out
