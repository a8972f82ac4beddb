// The Renderer interface's optional capabilities.
#include "c3reg/renderer.h"

#include "c3reg/error.h"

namespace c3reg {

void Renderer::render_occlusion(const RayTable&, const Eigen::Isometry3d&, double, cv::Mat*) const {
  fail("this renderer cannot render occlusion frames (render_occlusion is not implemented); choose one that can, "
       "such as 'embree'");
}

}  // namespace c3reg
