# Olympus CF-HQ190L video colonoscope (C3VD), for use as a `camera:` block.
# Values as the authors' public data loader gives them (DurrLab/C3VD python/exampleDataLoader.py): these are what
# the dataset was rendered with. The paper's Table 4 prints cx, cy one pixel larger (MATLAB's 1-based pixels) and
# a3 with the opposite sign; pixels here are 0-based with integer values at pixel centres.
plugin: omni
width_px: 1350
height_px: 1080
cx: 678.544839263292       # px, column of the optical centre
cy: 542.975887548343       # px, row of the optical centre
a0: 769.243600037458       # f(rho) = a0 + a2 rho^2 + a3 rho^3 + a4 rho^4 (no a1 term)
a2: -8.12770624150226e-4
a3: 6.25674244578925e-7    # positive, as the data loader has it (Table 4 prints it negative)
a4: -1.1966218214428e-9
c: 0.999986882249990       # stretch A = [[c, d], [e, 1]] (the paper's e, f, g)
d: 0.00288273829525059
e: -0.00296316513429569
stretch_convention: paper  # cuda_transposed reproduces the authors' CUDA renderer, 3-4 px apart at the periphery
