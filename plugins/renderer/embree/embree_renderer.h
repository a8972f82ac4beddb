// Embree 3 raycasting renderer: the BVH is built once over the static mesh, and each render moves the camera's
// rays into the model frame (T_model_camera), so a new model transform never touches the acceleration structure.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>
#include <vector>

#include "c3reg/renderer.h"

namespace c3reg {

enum class EmbreeBuildQuality { Low, Medium, High };  // High = spatial-split BVH (the paper's SBVH)

// Rays go to Embree in packets of 4, 8 or 16 (blocks of 2x2, 4x2, 4x4 pixels). On the project's AVX-512 machine
// packets of 16 traced 3.3x faster than one ray at a time (rtcIntersect1) and 1.05-1.25x faster than
// rtcIntersect1M streams. 0 picks the widest packet the CPU traces natively.
constexpr int kEmbreeAutoPacketWidth = 0;

class EmbreeRenderer final : public Renderer {
 public:
  // robust: RTC_SCENE_FLAG_ROBUST, watertight triangle tests. Without it about 8% of rays aimed at shared edges
  // slip through a closed mesh, and each such hole would be a false depth edge; it costs about 5% speed.
  // threads: the team of one render outside a parallel region (0 = OpenMP's default, every core); inside one (a
  // population or frames scored in parallel) a render runs on its calling thread alone.
  explicit EmbreeRenderer(EmbreeBuildQuality quality = EmbreeBuildQuality::High, bool robust = true,
                          int packet_width = kEmbreeAutoPacketWidth, int threads = 0);
  ~EmbreeRenderer() override;
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;

  // Shares the mesh's face indices with Embree (no copy): the mesh must stay alive and unchanged.
  void set_mesh(const Mesh& mesh) override;
  void render(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, unsigned outputs,
              RenderResult* result) const override;
  // Each ray is traced on past its hits (packets again) until a surface facing the first one's way, nothing, or
  // max_distance_mm; most rays end after two hits.
  void render_occlusion(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, double max_distance_mm,
                        cv::Mat* occlusion) const override;

  int packet_width() const { return packet_width_; }  // 4, 8 or 16 (auto resolved)

 private:
  void check_can_render(const RayTable& rays) const;
  static void on_device_error(void* self, RTCError code, const char* message);
  void throw_if_device_failed(const std::string& during);

  EmbreeBuildQuality quality_;
  bool robust_;
  int packet_width_;
  int threads_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  // float3 at a 16-byte stride: Embree reads every vertex (the last one too) with a 16-byte load.
  std::vector<float> vertices_xyz_pad_mm_;

  std::mutex error_mutex_;
  std::string device_error_;  // first error the device reported since the last check
};

}  // namespace c3reg
