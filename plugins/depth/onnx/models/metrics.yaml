model: /work/dn/run1/depth_pix2pix.onnx
opencv: 4.6.0
threads: 2
machine: 2 cores, Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
splits:
  heldout_texture:
    frames: 60
    sequences:
    - test-texture-ph201
    - test-texture-ph202
    - test-texture-ph203
    abs_rel: 0.111
    abs_rel_median: 0.1013
    abs_rel_worst: 0.1793
    rmse_mm: 4.879
    delta_1.25: 0.8932
    ms_per_frame_median: 22.7
  unseen_mesh:
    frames: 40
    sequences:
    - test-mesh-ascending
    - test-mesh-ph299
    abs_rel: 0.1324
    abs_rel_median: 0.1242
    abs_rel_worst: 0.2287
    rmse_mm: 5.699
    delta_1.25: 0.8282
    ms_per_frame_median: 25.2
  train:
    frames: 960
    sequences:
    - train-ph201-mucosa_a
    - train-ph201-mucosa_b
    - train-ph201-mucosa_c
    - train-ph202-mucosa_a
    - train-ph202-mucosa_b
    - train-ph202-mucosa_c
    - train-ph203-mucosa_a
    - train-ph203-mucosa_b
    - train-ph203-mucosa_c
    - train-ph204-mucosa_a
    - train-ph204-mucosa_b
    - train-ph204-mucosa_c
    - train-ph205-mucosa_a
    - train-ph205-mucosa_b
    - train-ph205-mucosa_c
    - train-ph206-mucosa_a
    - train-ph206-mucosa_b
    - train-ph206-mucosa_c
    - train-transverse-mucosa_a-0
    - train-transverse-mucosa_a-1
    - train-transverse-mucosa_b-0
    - train-transverse-mucosa_b-1
    - train-transverse-mucosa_c-0
    - train-transverse-mucosa_c-1
    abs_rel: 0.0933
    abs_rel_median: 0.0902
    abs_rel_worst: 0.2743
    rmse_mm: 4.052
    delta_1.25: 0.9277
    ms_per_frame_median: 22.1
