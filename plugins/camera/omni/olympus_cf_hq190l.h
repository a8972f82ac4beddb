// The Olympus CF-HQ190L colonoscope of C3VD, with the intrinsics the dataset was rendered with (the authors' data
// loader, DurrLab/C3VD python/exampleDataLoader.py). The paper's Table 4 prints cx, cy one pixel larger (MATLAB's
// 1-based pixels) and a3 with the opposite sign. Defaults of the `omni` plugin; configs/cameras/ repeats them.
#pragma once

namespace c3reg {
namespace olympus_cf_hq190l {

constexpr int kWidthPx = 1350;
constexpr int kHeightPx = 1080;
constexpr double kCxPx = 678.544839263292;  // 0-based
constexpr double kCyPx = 542.975887548343;
constexpr double kA0 = 769.243600037458;
constexpr double kA2 = -8.12770624150226e-4;
constexpr double kA3 = 6.25674244578925e-7;
constexpr double kA4 = -1.1966218214428e-9;
constexpr double kC = 0.999986882249990;
constexpr double kD = 0.00288273829525059;
constexpr double kE = -0.00296316513429569;

}  // namespace olympus_cf_hq190l
}  // namespace c3reg
