// Adapter: registers the `omni` camera (Scaramuzza's omnidirectional model; defaults = C3VD's Olympus CF-HQ190L).
#include <cstdio>

#include "c3reg/plugin.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"

namespace {

namespace oly = c3reg::olympus_cf_hq190l;

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Camera;
  info.name = "omni";
  info.doc = "Scaramuzza omnidirectional model (C3VD eqs. 3-4): [u',v'] = A^-1 ([u,v] - [cx,cy]), ray = "
             "normalize(u', v', a0 + a2 rho^2 + a3 rho^3 + a4 rho^4), rho = |[u',v']|, A = [[c, d], [e, 1]]; "
             "0-based pixels, z forward. Defaults: Olympus CF-HQ190L as C3VD was rendered.";
  info.params = {
      ParamSpec::Int("width_px", oly::kWidthPx, 1, 65536, "image width (columns)"),
      ParamSpec::Int("height_px", oly::kHeightPx, 1, 65536, "image height (rows)"),
      ParamSpec::Double("cx", oly::kCxPx, -1e5, 1e5, "px", "optical centre column, 0-based (MATLAB's value - 1)"),
      ParamSpec::Double("cy", oly::kCyPx, -1e5, 1e5, "px", "optical centre row, 0-based (MATLAB's value - 1)"),
      ParamSpec::Double("a0", oly::kA0, 1e-9, 1e9, "px", "f(0), the constant term of the polynomial (> 0: +z ahead)"),
      ParamSpec::Double("a2", oly::kA2, -1e3, 1e3, "1/px", "coefficient of rho^2 in f(rho)"),
      ParamSpec::Double("a3", oly::kA3, -1e3, 1e3, "1/px^2", "coefficient of rho^3 in f(rho)"),
      ParamSpec::Double("a4", oly::kA4, -1e3, 1e3, "1/px^3", "coefficient of rho^4 in f(rho)"),
      ParamSpec::Double("c", oly::kC, -10, 10, "", "stretch matrix entry A(0,0) (the paper's e)"),
      ParamSpec::Double("d", oly::kD, -10, 10, "", "stretch matrix entry A(0,1) (the paper's f)"),
      ParamSpec::Double("e", oly::kE, -10, 10, "", "stretch matrix entry A(1,0) (the paper's g)"),
      ParamSpec::Choice("stretch_convention", "paper", {"paper", "cuda_transposed"},
                        "paper: A = [[c,d],[e,1]]; cuda_transposed: A = [[c,e],[d,1]] (the authors' CUDA renderer)"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    const c3reg::StretchConvention convention = p.get_string("stretch_convention") == "cuda_transposed"
                                                    ? c3reg::StretchConvention::CudaTransposed
                                                    : c3reg::StretchConvention::Paper;
    return std::make_unique<c3reg::OmniCamera>(
        static_cast<int>(p.get_int("width_px")), static_cast<int>(p.get_int("height_px")), p.get_double("cx"),
        p.get_double("cy"), p.get_double("a0"), p.get_double("a2"), p.get_double("a3"), p.get_double("a4"),
        p.get_double("c"), p.get_double("d"), p.get_double("e"), convention);
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("omni", register_all)
