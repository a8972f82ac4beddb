// Embree renderer: one BVH over the static mesh, rays moved into the model frame per render, image tiles traced
// in parallel as coherent packets, and only the requested buffers written.
#include "embree_renderer.h"

#include <omp.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {
namespace {

constexpr float kTnearMm = 1e-4f;  // rays start at the camera; only self-hits at t ~ 0 are excluded
constexpr float kNoLimitMm = std::numeric_limits<float>::infinity();
// Unit of parallel work, a multiple of every packet block; 4x4 to 32x16 tiles all traced within 5% of each other.
constexpr int kTileWidthPx = 16, kTileHeightPx = 16;

static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(unsigned), "faces are shared with Embree as packed uint3");

struct Pose {
  Eigen::Matrix3f R_model_camera;
  Eigen::Vector3f camera_origin_model_mm;
};

// Output pointers; null where the buffer was not asked for.
struct Outputs {
  float* depth_mm = nullptr;
  int32_t* primitive_id = nullptr;
  Eigen::Vector3f* normals_camera = nullptr;  // cv::Vec3f has the same layout
  float* shading = nullptr;
  Eigen::Vector3f* hit_point_model = nullptr;
};

inline void store_miss(const Outputs& out, std::size_t i) {
  if (out.depth_mm) out.depth_mm[i] = 0.f;
  if (out.primitive_id) out.primitive_id[i] = -1;
  if (out.normals_camera) out.normals_camera[i].setZero();
  if (out.shading) out.shading[i] = 0.f;
  if (out.hit_point_model) out.hit_point_model[i].setZero();
}

// t is in units of the ray's direction, which is R·ray_camera: for unit ray_camera it is the distance in mm, and
// the camera-frame hit point is t·ray_camera for any length, so depth along z is t·ray_camera.z.
inline void store_hit(const Outputs& out, std::size_t i, const Eigen::Vector3f& ray_camera, float t,
                      const Eigen::Vector3f& Ng_model, unsigned primitive, const Pose& pose) {
  if (out.depth_mm) out.depth_mm[i] = t * ray_camera.z();
  if (out.primitive_id) out.primitive_id[i] = static_cast<int32_t>(primitive);
  if (out.normals_camera || out.shading) {
    Eigen::Vector3f n_camera = (pose.R_model_camera.transpose() * Ng_model).normalized();
    float cos_ray_normal = n_camera.dot(ray_camera) / ray_camera.norm();
    if (cos_ray_normal > 0.f) {  // Embree's Ng follows the winding; the camera may see either side
      n_camera = -n_camera;
    } else {
      cos_ray_normal = -cos_ray_normal;
    }
    if (out.normals_camera) out.normals_camera[i] = n_camera;
    if (out.shading) out.shading[i] = 0.1f + 0.9f * std::min(cos_ray_normal, 1.f);
  }
  if (out.hit_point_model) {
    out.hit_point_model[i] = pose.camera_origin_model_mm + t * (pose.R_model_camera * ray_camera);
  }
}

struct Tile {
  int x0, y0, x1, y1;  // pixel range [x0, x1) × [y0, y1)
};

RTCIntersectContext coherent_context() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // primary rays of neighbouring pixels
  return context;
}

// A packet of N = kBlockW x kBlockH rays and the Embree call that traces it.
template <int N, class RayHitN, void (*IntersectN)(const int*, RTCScene, RTCIntersectContext*, RayHitN*), int BlockW,
          int BlockH>
struct Packet {
  static_assert(BlockW * BlockH == N, "a block holds one packet");
  using RayHit = RayHitN;
  static constexpr int kSize = N, kBlockW = BlockW, kBlockH = BlockH;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context, RayHit* rayhit) {
    IntersectN(valid, scene, context, rayhit);
  }
};
using Packet4 = Packet<4, RTCRayHit4, rtcIntersect4, 2, 2>;
using Packet8 = Packet<8, RTCRayHit8, rtcIntersect8, 4, 2>;
using Packet16 = Packet<16, RTCRayHit16, rtcIntersect16, 4, 4>;

// Lane k of a packet as a ray from the camera origin along `dir_model`, up to tfar_mm, with no hit yet.
template <class RayHit>
inline void start_lane(RayHit* rh, int k, const Pose& pose, const Eigen::Vector3f& dir_model, float tfar_mm) {
  rh->ray.tnear[k] = kTnearMm;
  rh->ray.tfar[k] = tfar_mm;
  rh->ray.time[k] = 0.f;
  rh->ray.mask[k] = ~0u;
  rh->ray.id[k] = k;
  rh->ray.flags[k] = 0;
  rh->ray.org_x[k] = pose.camera_origin_model_mm.x();
  rh->ray.org_y[k] = pose.camera_origin_model_mm.y();
  rh->ray.org_z[k] = pose.camera_origin_model_mm.z();
  rh->ray.dir_x[k] = dir_model.x();
  rh->ray.dir_y[k] = dir_model.y();
  rh->ray.dir_z[k] = dir_model.z();
  rh->hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
}

// Square-ish blocks of N pixels keep a packet's rays close together, so they share most BVH nodes.
template <class P>
void trace_tile_packets(RTCScene scene, const RayTable& rays, const Pose& pose, const Outputs& out, Tile tile) {
  constexpr int N = P::kSize;
  static_assert(kTileWidthPx % P::kBlockW == 0 && kTileHeightPx % P::kBlockH == 0, "blocks tile the tile");
  RTCIntersectContext context = coherent_context();
  alignas(64) typename P::RayHit rh;
  alignas(64) int valid[N];
  std::size_t pixel[N];
  for (int by = tile.y0; by < tile.y1; by += P::kBlockH) {
    for (int bx = tile.x0; bx < tile.x1; bx += P::kBlockW) {
      int valid_count = 0;
      for (int k = 0; k < N; ++k) {
        const int u = bx + k % P::kBlockW, v = by + k / P::kBlockW;
        valid[k] = 0;
        pixel[k] = 0;
        if (u >= tile.x1 || v >= tile.y1) {  // past the image's edge: an idle lane with a valid direction
          start_lane(&rh, k, pose, Eigen::Vector3f::UnitZ(), kNoLimitMm);
          continue;
        }
        const std::size_t i = rays.index(u, v);
        pixel[k] = i;
        start_lane(&rh, k, pose, pose.R_model_camera * rays.ray_camera[i], kNoLimitMm);
        if (rays.active[i]) {
          valid[k] = -1;
          ++valid_count;
        } else {
          store_miss(out, i);
        }
      }
      if (valid_count > 0) P::intersect(valid, scene, &context, &rh);
      for (int k = 0; k < N; ++k) {
        if (!valid[k]) continue;
        if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
          store_miss(out, pixel[k]);
        } else {
          store_hit(out, pixel[k], rays.ray_camera[pixel[k]], rh.ray.tfar[k],
                    Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]), rh.hit.primID[k], pose);
        }
      }
    }
  }
}

void trace_tile(int packet_width, RTCScene scene, const RayTable& rays, const Pose& pose, const Outputs& out,
                Tile tile) {
  switch (packet_width) {
    case 4: return trace_tile_packets<Packet4>(scene, rays, pose, out, tile);
    case 8: return trace_tile_packets<Packet8>(scene, rays, pose, out, tile);
    default: return trace_tile_packets<Packet16>(scene, rays, pose, out, tile);
  }
}

// Occlusion: a packet's rays are traced on past each hit until they meet a surface facing the way their first hit
// faces (255), leave the range, or miss (0). Embree's Ng follows the triangle's winding, so "facing the same way"
// is the sign of Ng·dir; a consistently wound mesh needs no particular orientation.
constexpr int kMaxOcclusionLayers = 64;  // a ray crossing more surfaces than this within range counts as occluding

inline float step_past_hit_mm(float t) { return 1e-3f + 1e-5f * t; }  // beyond float error at t, below any fold

template <class P>
void occlusion_tile_packets(RTCScene scene, const RayTable& rays, const Pose& pose, float max_distance_mm,
                            uint8_t* occlusion, Tile tile) {
  constexpr int N = P::kSize;
  RTCIntersectContext context = coherent_context();
  alignas(64) typename P::RayHit rh;
  alignas(64) int valid[N];
  std::size_t pixel[N];
  int first_side[N];
  for (int by = tile.y0; by < tile.y1; by += P::kBlockH) {
    for (int bx = tile.x0; bx < tile.x1; bx += P::kBlockW) {
      int live = 0;
      for (int k = 0; k < N; ++k) {
        const int u = bx + k % P::kBlockW, v = by + k / P::kBlockW;
        valid[k] = 0;
        first_side[k] = 0;
        const bool inside = u < tile.x1 && v < tile.y1;
        const std::size_t i = inside ? rays.index(u, v) : 0;
        pixel[k] = i;
        // The table's directions are unit: t is the distance from the camera origin, which the range is measured in.
        start_lane(&rh, k, pose, inside ? Eigen::Vector3f(pose.R_model_camera * rays.ray_camera[i]) : Eigen::Vector3f::UnitZ(),
                   max_distance_mm);
        if (!inside || !rays.active[i]) continue;
        valid[k] = -1;
        ++live;
      }
      for (int layer = 0; layer < kMaxOcclusionLayers && live > 0; ++layer) {
        for (int k = 0; k < N; ++k) rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        P::intersect(valid, scene, &context, &rh);
        for (int k = 0; k < N; ++k) {
          if (!valid[k]) continue;
          if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {  // nothing more within range
            valid[k] = 0;
            --live;
            continue;
          }
          const float facing = rh.hit.Ng_x[k] * rh.ray.dir_x[k] + rh.hit.Ng_y[k] * rh.ray.dir_y[k] +
                               rh.hit.Ng_z[k] * rh.ray.dir_z[k];
          const int side = facing < 0.f ? -1 : 1;
          if (first_side[k] == 0) {
            first_side[k] = side;
          } else if (side == first_side[k]) {
            occlusion[pixel[k]] = 255;
            valid[k] = 0;
            --live;
            continue;
          }
          rh.ray.tnear[k] = rh.ray.tfar[k] + step_past_hit_mm(rh.ray.tfar[k]);
          rh.ray.tfar[k] = max_distance_mm;
          if (!(rh.ray.tnear[k] < rh.ray.tfar[k])) {
            valid[k] = 0;
            --live;
          }
        }
      }
      if (live > 0)  // still crossing surfaces after kMaxOcclusionLayers: a pile of sheets, which hides something
        for (int k = 0; k < N; ++k)
          if (valid[k]) occlusion[pixel[k]] = 255;
    }
  }
}

void occlusion_tile(int packet_width, RTCScene scene, const RayTable& rays, const Pose& pose, float max_distance_mm,
                    uint8_t* occlusion, Tile tile) {
  switch (packet_width) {
    case 4: return occlusion_tile_packets<Packet4>(scene, rays, pose, max_distance_mm, occlusion, tile);
    case 8: return occlusion_tile_packets<Packet8>(scene, rays, pose, max_distance_mm, occlusion, tile);
    default: return occlusion_tile_packets<Packet16>(scene, rays, pose, max_distance_mm, occlusion, tile);
  }
}

// Runs fn(tile) over the image's tiles: in parallel, or on the calling thread alone inside an outer parallel region
// (a population, or frames, scored in parallel). omp_get_level, not omp_in_parallel: an outer region of one
// thread (a registration with threads: 1) is not "active", and a plain `omp parallel` would then fork a team of
// every core for each render; on a loaded machine its barrier waits for descheduled threads (a sweep's run, one
// thread each and two side by side, took 120.5 s instead of 70.7 s).
template <class Fn>
void for_each_tile(int rows, int cols, int threads, Fn fn) {
  const int tiles_x = (cols + kTileWidthPx - 1) / kTileWidthPx, tiles_y = (rows + kTileHeightPx - 1) / kTileHeightPx;
  const int tile_count = tiles_x * tiles_y;
  // The team is the renderer's own (its `threads` parameter), not a process-wide omp_set_num_threads.
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(team) if (omp_get_level() == 0)
  {
    // Embree asks for flush-to-zero: denormals in the traversal are slow. Restored so the caller's maths is
    // untouched.
    const unsigned saved_csr = _mm_getcsr();
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#pragma omp for schedule(dynamic)
    for (int t = 0; t < tile_count; ++t) {
      Tile tile;
      tile.x0 = (t % tiles_x) * kTileWidthPx;
      tile.y0 = (t / tiles_x) * kTileHeightPx;
      tile.x1 = std::min(tile.x0 + kTileWidthPx, cols);
      tile.y1 = std::min(tile.y0 + kTileHeightPx, rows);
      fn(tile);
    }
    _mm_setcsr(saved_csr);
  }
}

template <class T>
T* output_buffer(bool wanted, int rows, int cols, int type, cv::Mat* mat) {
  if (!wanted) return nullptr;
  mat->create(rows, cols, type);  // reuses the caller's buffer when it already has this size and type
  return reinterpret_cast<T*>(mat->ptr());
}

}  // namespace

EmbreeRenderer::EmbreeRenderer(EmbreeBuildQuality quality, bool robust, int packet_width, int threads)
    : quality_(quality), robust_(robust), packet_width_(packet_width), threads_(threads) {
  if (threads < 0) fail("embree: threads " + std::to_string(threads) + " must be >= 0 (0 = every core)");
  if (packet_width != kEmbreeAutoPacketWidth && packet_width != 4 && packet_width != 8 && packet_width != 16) {
    fail("embree: packet width " + std::to_string(packet_width) + " is not one of 0 (auto), 4, 8, 16");
  }
  device_ = rtcNewDevice(nullptr);
  if (!device_) {
    fail("embree: cannot create a device (error code " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  }
  rtcSetDeviceErrorFunction(device_, &EmbreeRenderer::on_device_error, this);
  if (packet_width_ == kEmbreeAutoPacketWidth) {
    packet_width_ = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)  ? 16
                    : rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                                                                                               : 4;
  }
}

EmbreeRenderer::~EmbreeRenderer() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeRenderer::on_device_error(void* self, RTCError code, const char* message) {
  auto* renderer = static_cast<EmbreeRenderer*>(self);
  std::lock_guard<std::mutex> lock(renderer->error_mutex_);
  if (renderer->device_error_.empty()) {
    renderer->device_error_ = "error " + std::to_string(code) + ": " + (message ? message : "(no message)");
  }
}

void EmbreeRenderer::throw_if_device_failed(const std::string& during) {
  std::string error;
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    error.swap(device_error_);
  }
  if (!error.empty()) fail("embree: " + during + " failed: " + error);
}

void EmbreeRenderer::set_mesh(const Mesh& mesh) {
  check_renderable(mesh, "embree");  // Embree does not check indices; one out of range would crash the BVH build
  if (scene_) {
    rtcReleaseScene(scene_);
    scene_ = nullptr;
  }

  vertices_xyz_pad_mm_.assign(4 * mesh.vertices_mm.size(), 0.f);
  for (std::size_t v = 0; v < mesh.vertices_mm.size(); ++v) {
    std::copy_n(mesh.vertices_mm[v].data(), 3, &vertices_xyz_pad_mm_[4 * v]);
  }

  const RTCBuildQuality quality = quality_ == EmbreeBuildQuality::Low      ? RTC_BUILD_QUALITY_LOW
                                  : quality_ == EmbreeBuildQuality::Medium ? RTC_BUILD_QUALITY_MEDIUM
                                                                           : RTC_BUILD_QUALITY_HIGH;
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices_xyz_pad_mm_.data(),
                             0, 4 * sizeof(float), mesh.vertices_mm.size());
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.faces.data(), 0,
                             sizeof(Eigen::Vector3i), mesh.faces.size());
  rtcSetGeometryBuildQuality(geometry, quality);
  rtcCommitGeometry(geometry);

  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, quality);
  rtcSetSceneFlags(scene_, robust_ ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcAttachGeometryByID(scene_, geometry, 0);  // geomID 0: primID is then the face index
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  throw_if_device_failed("building the BVH of " + std::to_string(mesh.faces.size()) + " triangles");
}

void EmbreeRenderer::check_can_render(const RayTable& rays) const {
  if (!scene_) fail("embree: render() called before set_mesh()");
  check_ray_table(rays, "embree");
}

void EmbreeRenderer::render(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, unsigned outputs,
                            RenderResult* result) const {
  check_can_render(rays);

  const int rows = rays.height_px, cols = rays.width_px;
  Outputs out;
  out.depth_mm = output_buffer<float>(outputs & kRenderDepth, rows, cols, CV_32F, &result->depth_mm);
  out.primitive_id = output_buffer<int32_t>(outputs & kRenderPrimitive, rows, cols, CV_32S, &result->primitive_id);
  out.normals_camera =
      output_buffer<Eigen::Vector3f>(outputs & kRenderNormals, rows, cols, CV_32FC3, &result->normals_camera);
  out.shading = output_buffer<float>(outputs & kRenderShading, rows, cols, CV_32F, &result->shading);
  out.hit_point_model =
      output_buffer<Eigen::Vector3f>(outputs & kRenderHitPoint, rows, cols, CV_32FC3, &result->hit_point_model);

  Pose pose;
  pose.R_model_camera = T_model_camera.linear().cast<float>();
  pose.camera_origin_model_mm = T_model_camera.translation().cast<float>();

  const int packet_width = packet_width_;
  RTCScene scene = scene_;
  for_each_tile(rows, cols, threads_, [&](Tile tile) { trace_tile(packet_width, scene, rays, pose, out, tile); });
}

void EmbreeRenderer::render_occlusion(const RayTable& rays, const Eigen::Isometry3d& T_model_camera,
                                      double max_distance_mm, cv::Mat* occlusion) const {
  check_can_render(rays);
  if (!(max_distance_mm > 0)) fail("embree: occlusion range " + std::to_string(max_distance_mm) + " mm must be > 0");
  const int rows = rays.height_px, cols = rays.width_px;
  occlusion->create(rows, cols, CV_8U);
  occlusion->setTo(0);
  uint8_t* occ = occlusion->ptr<uint8_t>();
  Pose pose;
  pose.R_model_camera = T_model_camera.linear().cast<float>();
  pose.camera_origin_model_mm = T_model_camera.translation().cast<float>();
  const int packet_width = packet_width_;
  const float range = static_cast<float>(max_distance_mm);
  RTCScene scene = scene_;
  for_each_tile(rows, cols, threads_,
                [&](Tile tile) { occlusion_tile(packet_width, scene, rays, pose, range, occ, tile); });
}

}  // namespace c3reg
