// The renderer's ray rate against bare Embree loops over the very same rays, in one run (issue 13): how far the
// renderer's packets, tiling and output writing are from what Embree itself gives on this machine, and which
// Embree call traces these rays fastest. One thread, so the figures are per core and not a scheduling question.
//
//   bench_ray_rate MESH.obj [SCALE=0.125] [REPETITIONS=20] [CENTERLINE.txt]
//
// The camera is C3VD's Olympus omni model scaled by SCALE (0.125 = the first registration stage of 1350-px
// video), placed as `c3reg bench keyframe` places it: 40 % along the lumen's centreline, looking down it.
#include <embree3/rtcore.h>
#include <omp.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.h"
#include "c3reg/camera_model.h"
#include "c3reg/machine.h"
#include "c3reg/mesh.h"
#include "c3reg/ray_table.h"
#include "c3reg/error.h"
#include "c3reg/synth/trajectory.h"
#include "embree_renderer.h"

namespace {

// The active rays of the table, moved into the model frame once: the bare loops time Embree and nothing else.
struct ModelRays {
  std::vector<float> ox, oy, oz, dx, dy, dz;
  std::vector<float> z;   // camera-frame z of each unit direction
};

ModelRays model_rays(const c3reg::RayTable& rays, const Eigen::Isometry3d& T_model_camera) {
  ModelRays m;
  const Eigen::Matrix3f R = T_model_camera.linear().cast<float>();
  const Eigen::Vector3f o = T_model_camera.translation().cast<float>();
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      const std::size_t i = rays.index(u, v);
      if (!rays.active[i]) continue;
      const Eigen::Vector3f d = R * rays.ray_camera[i];
      m.ox.push_back(o.x()), m.oy.push_back(o.y()), m.oz.push_back(o.z());
      m.dx.push_back(d.x()), m.dy.push_back(d.y()), m.dz.push_back(d.z());
      m.z.push_back(rays.ray_camera[i].z());
    }
  return m;
}

RTCIntersectContext context(bool coherent) {
  RTCIntersectContext c;
  rtcInitIntersectContext(&c);
  c.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  return c;
}

// Active ray i of m as a ray with no hit yet, reaching tfar (in units of its unit direction: mm).
void start_ray(const ModelRays& m, std::size_t i, float tfar, RTCRayHit* rh) {
  rh->ray.org_x = m.ox[i], rh->ray.org_y = m.oy[i], rh->ray.org_z = m.oz[i];
  rh->ray.dir_x = m.dx[i], rh->ray.dir_y = m.dy[i], rh->ray.dir_z = m.dz[i];
  rh->ray.tnear = 1e-4f, rh->ray.tfar = tfar, rh->ray.time = 0, rh->ray.mask = ~0u, rh->ray.id = 0, rh->ray.flags = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
}

// One ray at a time, in row order; tfar_z_mm > 0 ends each ray at that camera-frame depth (a ray at or past 90°
// off axis, z <= 0, never reaches a positive depth and is traced in full).
float trace_single(RTCScene scene, const ModelRays& m, float tfar_z_mm = 0) {
  RTCIntersectContext c = context(false);
  float sum = 0;
  for (std::size_t i = 0; i < m.ox.size(); ++i) {
    RTCRayHit rh;
    start_ray(m, i, tfar_z_mm > 0 && m.z[i] > 0 ? tfar_z_mm / m.z[i] : 1e30f, &rh);
    rtcIntersect1(scene, &c, &rh);
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) sum += rh.ray.tfar;
  }
  return sum;
}

// rtcIntersect1M over the whole image as one stream (Embree forms its own packets from it).
float trace_stream(RTCScene scene, const ModelRays& m, std::vector<RTCRayHit>* buffer) {
  RTCIntersectContext c = context(true);
  const std::size_t n = m.ox.size();
  buffer->resize(n);
  for (std::size_t i = 0; i < n; ++i) start_ray(m, i, 1e30f, &(*buffer)[i]);
  rtcIntersect1M(scene, &c, buffer->data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
  float sum = 0;
  for (const auto& rh : *buffer)
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) sum += rh.ray.tfar;
  return sum;
}

// Packets of 8 rays, consecutive active rays of a row (the simplest coherent order).
float trace_packets8(RTCScene scene, const ModelRays& m) {
  RTCIntersectContext c = context(true);
  float sum = 0;
  const std::size_t n = m.ox.size();
  for (std::size_t b = 0; b < n; b += 8) {
    alignas(32) RTCRayHit8 rh;
    alignas(32) int valid[8];
    for (int k = 0; k < 8; ++k) {
      const std::size_t i = std::min(b + k, n - 1);
      valid[k] = b + k < n ? -1 : 0;
      rh.ray.org_x[k] = m.ox[i], rh.ray.org_y[k] = m.oy[i], rh.ray.org_z[k] = m.oz[i];
      rh.ray.dir_x[k] = m.dx[i], rh.ray.dir_y[k] = m.dy[i], rh.ray.dir_z[k] = m.dz[i];
      rh.ray.tnear[k] = 1e-4f, rh.ray.tfar[k] = 1e30f, rh.ray.time[k] = 0, rh.ray.mask[k] = ~0u;
      rh.ray.id[k] = k, rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene, &c, &rh);
    for (int k = 0; k < 8; ++k)
      if (valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) sum += rh.ray.tfar[k];
  }
  return sum;
}

// Embree reports failures only through this callback: a failed call would otherwise time as plausible nonsense.
void on_device_error(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "bench_ray_rate: embree error %d: %s\n", static_cast<int>(code), message ? message : "");
  std::exit(1);
}

RTCScene bare_scene(RTCDevice device, const c3reg::Mesh& mesh, std::vector<float>* vertices) {
  vertices->assign(4 * mesh.vertices_mm.size(), 0.f);
  for (std::size_t v = 0; v < mesh.vertices_mm.size(); ++v)
    std::copy_n(mesh.vertices_mm[v].data(), 3, &(*vertices)[4 * v]);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices->data(), 0, 4 * sizeof(float),
                             mesh.vertices_mm.size());
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.faces.data(), 0,
                             sizeof(Eigen::Vector3i), mesh.faces.size());
  rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(g);
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);  // as the renderer's default
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  return scene;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH.obj [SCALE=0.125] [REPETITIONS=20] [CENTERLINE.txt]\n", argv[0]);
    return 2;
  }
  try {
    const std::string mesh_path = argv[1];
    const double scale = argc > 2 ? std::stod(argv[2]) : 0.125;
    const int repetitions = argc > 3 ? std::stoi(argv[3]) : 20;
    if (!(scale > 0 && scale <= 1) || repetitions < 1) c3reg::fail("SCALE must be in (0, 1] and REPETITIONS >= 1");
    omp_set_num_threads(1);
    // As the renderer does around its tiles: denormals in Embree's traversal are slow.
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);

    const std::shared_ptr<const c3reg::CameraModel> camera = c3reg::bench::olympus_camera(scale);
    const c3reg::Mesh mesh = c3reg::load_obj(mesh_path);
    const Eigen::Isometry3d pose = c3reg::synth::pose_down_lumen(mesh, argc > 4 ? argv[4] : "");
    const c3reg::RayTable rays = c3reg::make_ray_table(*camera, cv::Mat());
    const ModelRays m = model_rays(rays, pose);
    const double n_rays = static_cast<double>(m.ox.size());

    c3reg::EmbreeRenderer renderer;
    renderer.set_mesh(mesh);
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) c3reg::fail("cannot create an Embree device");
    rtcSetDeviceErrorFunction(device, on_device_error, nullptr);
    std::vector<float> vertices;
    RTCScene scene = bare_scene(device, mesh, &vertices);

    std::printf("machine: %s\n", c3reg::machine_summary().c_str());
    std::printf("mesh: %s (%zu triangles)\n", mesh_path.c_str(), mesh.faces.size());
    std::printf("image: %dx%d (scale %g), %.0f active rays, one thread, medians of %d\n", rays.width_px,
                rays.height_px, scale, n_rays, repetitions);
    std::printf("%-44s %10s %12s %16s\n", "what", "ms", "Mrays/s", "vs fastest bare");
    struct Timing {
      std::string what;
      double ms;
      bool full_bare_loop;  // a bare Embree loop over the whole rays: what "fastest bare" is taken over
    };
    std::vector<Timing> timings;
    c3reg::RenderResult result;
    volatile float sink = 0;
    std::vector<RTCRayHit> stream;
    timings.push_back({"renderer, depth only (packets of " + std::to_string(renderer.packet_width()) + ")",
                       c3reg::bench::median_ms([&] { renderer.render(rays, pose, c3reg::kRenderDepth, &result); }, repetitions),
                       false});
    timings.push_back({"bare rtcIntersect1, row order",
                       c3reg::bench::median_ms([&] { sink = trace_single(scene, m); }, repetitions), true});
    for (float depth_mm : {100.f, 50.f, 30.f})
      timings.push_back({"bare rtcIntersect1, ended at depth " + std::to_string(static_cast<int>(depth_mm)) + " mm",
                         c3reg::bench::median_ms([&] { sink = trace_single(scene, m, depth_mm); }, repetitions), false});
    timings.push_back({"bare rtcIntersect8, row runs of 8",
                       c3reg::bench::median_ms([&] { sink = trace_packets8(scene, m); }, repetitions), true});
    timings.push_back({"bare rtcIntersect1M, one stream",
                       c3reg::bench::median_ms([&] { sink = trace_stream(scene, m, &stream); }, repetitions), true});
    double fastest_bare = 1e300;
    for (const auto& t : timings)
      if (t.full_bare_loop) fastest_bare = std::min(fastest_bare, t.ms);
    for (const auto& t : timings)
      std::printf("%-44s %10.3f %12.3f %15.2fx\n", t.what.c_str(), t.ms, n_rays / t.ms / 1e3, t.ms / fastest_bare);
    (void)sink;
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ray_rate: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
