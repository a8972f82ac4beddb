// Raster renderer: chunks of triangles culled by bounding spheres against each cube face's field of rays, then each
// triangle tested against the rays in the grid cells under its projection. Compiled with -ffp-contract=off: the
// edge test is watertight only if a shared edge's plane is computed bit for bit the same for both its triangles.
#include "raster_renderer.h"

#include <omp.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {
namespace {

constexpr float kTnearMm = 1e-4f;  // as the Embree renderer: only self-hits at the camera centre are excluded
constexpr float kNoHit = std::numeric_limits<float>::infinity();
constexpr float kBoxPad = 1e-5f;   // face coordinates: a ray on a triangle's border must not fall outside its box
constexpr std::size_t kMaxCachedTables = 8;

using Vec3 = Eigen::Vector3f;

// Spreads the low 10 bits of x to every third bit: one axis of a 30-bit Morton code.
uint32_t spread_bits(uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

// The nearest hit so far of each binned ray (face after face, in cell order), and its triangle.
struct DepthBuffer {
  std::vector<float> t_mm;
  std::vector<int32_t> triangle;
  void reset(const PixelBins& bins) {
    t_mm.assign(bins.binned_rays, kNoHit);
    triangle.assign(bins.binned_rays, -1);
  }
};

// Nearest first; between equal distances the lower triangle index, so the image does not depend on the order triangles
// are drawn in (chunks, threads).
inline bool nearer(float t, int32_t tri, float best_t, int32_t best_tri) {
  return t < best_t || (t == best_t && best_tri >= 0 && tri < best_tri);
}

// A triangle in the camera frame, ready for ray tests: the ray along unit d hits it where every signed edge plane
// s_k (N_k · d) >= 0, at distance t = plane_offset / (normal · d), which lies within [t_min_mm, t_max_mm].
struct TriangleSetup {
  std::array<Vec3, 3> v;  // camera-frame vertices (mm)
  std::array<Vec3, 3> edge_normal;
  std::array<float, 3> edge_sign;
  Vec3 normal;
  float plane_offset;
  float t_min_mm, t_max_mm;
};

// A triangle whose plane passes closer to the camera centre than this fraction of its farthest corner's distance is
// seen edge-on: it covers no ray beyond rounding, and its edge planes would nearly coincide.
constexpr float kEdgeOnRelative = 1e-5f;

void transform_corners(const Vec3* corners_model_mm, const Eigen::Matrix3f& R_camera_model,
                       const Vec3& origin_model_mm, TriangleSetup* s) {
  for (int k = 0; k < 3; ++k) s->v[k] = R_camera_model * (corners_model_mm[k] - origin_model_mm);
}

// The rest of the setup, once the corners are in the camera frame. False for a triangle no ray can hit (zero area,
// or edge-on to the camera centre).
bool setup_triangle(const Eigen::Vector3i& face, TriangleSetup* s) {
  // det(v0, v1, v2) from the short edge vectors: accurate, where v_a · (v_b × v_c) of three long, nearly parallel
  // vectors would be all rounding for a small, distant triangle.
  s->normal = (s->v[1] - s->v[0]).cross(s->v[2] - s->v[0]);
  s->plane_offset = s->normal.dot(s->v[0]);
  // Bounds without square roots (this runs for every triangle near the view): |x|_inf <= |x|_2 <= |x|_1.
  float far_mm = 0, near_mm = std::numeric_limits<float>::infinity(), longest_edge_mm = 0;
  for (int k = 0; k < 3; ++k) {
    far_mm = std::max(far_mm, s->v[k].lpNorm<1>());
    near_mm = std::min(near_mm, s->v[k].lpNorm<Eigen::Infinity>());
    longest_edge_mm = std::max(longest_edge_mm, (s->v[(k + 1) % 3] - s->v[k]).lpNorm<1>());
  }
  if (!(std::abs(s->plane_offset) > kEdgeOnRelative * s->normal.lpNorm<1>() * far_mm)) return false;  // and NaN
  const float orientation = s->plane_offset > 0.f ? 1.f : -1.f;
  for (int k = 0; k < 3; ++k) {
    // Edge k joins corners k and k+1; its plane through the camera centre is built from the corner with the lower
    // vertex index first, so the triangle on the other side of a shared edge gets the identical plane. lo × (hi - lo)
    // is lo × hi without the cancellation. With the corners in order, N_k · v_opposite = det(v0, v1, v2).
    const int a = k, b = (k + 1) % 3;
    const bool ordered = face[a] < face[b];
    const Vec3& lo = ordered ? s->v[a] : s->v[b];
    const Vec3& hi = ordered ? s->v[b] : s->v[a];
    s->edge_normal[k] = lo.cross(hi - lo);
    s->edge_sign[k] = ordered ? orientation : -orientation;
  }
  // Every point of the triangle is within its longest edge of each corner: a hit outside this range (loose, from the
  // norms above) is a ray that passed the edge tests by rounding.
  s->t_min_mm = (near_mm - longest_edge_mm) * (1.f - 1e-4f);
  s->t_max_mm = far_mm * (1.f + 1e-4f);
  return true;
}

// Sutherland-Hodgman: the part of a convex polygon with n·x >= 0.
int clip_polygon(const Vec3* in, int n_in, const Vec3& n, Vec3* out) {
  int n_out = 0;
  for (int i = 0; i < n_in; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % n_in];
    const float da = n.dot(a), db = n.dot(b);
    if (da >= 0.f) out[n_out++] = a;
    if ((da >= 0.f) != (db >= 0.f)) out[n_out++] = a + (b - a) * (da / (da - db));
  }
  return n_out;
}

// The range of grid cells on `face` that the triangle's rays can lie in; false when there are none.
struct CellRange {
  int p_lo, p_hi, q_lo, q_hi;
  // The triangle's box in face coordinates (padded), or the whole grid when it could not be projected.
  float p_min, p_max, q_min, q_max;
};

bool cell_range(const CubeFace& face, const TriangleSetup& s, bool inside_all_planes, CellRange* range) {
  float p_min = kNoHit, p_max = -kNoHit, q_min = kNoHit, q_max = -kNoHit;
  auto include = [&](const Vec3& x) {
    const float a = face.axis_coordinate(x);
    const float p = x[face.u_axis] / a, q = x[face.v_axis] / a;
    p_min = std::min(p_min, p);
    p_max = std::max(p_max, p);
    q_min = std::min(q_min, q);
    q_max = std::max(q_max, q);
  };
  bool whole_face = false;
  if (!inside_all_planes) {
    // Which corners lie inside each of the four planes bounding the face's rays.
    int outside_all = 0, all_inside = 1;
    for (int k = 0; k < 4; ++k) {
      const Vec3& n = face.bound_planes[k];
      const int inside = (n.dot(s.v[0]) >= 0.f) + (n.dot(s.v[1]) >= 0.f) + (n.dot(s.v[2]) >= 0.f);
      if (inside == 0) outside_all = 1;
      if (inside != 3) all_inside = 0;
    }
    if (outside_all) return false;
    if (all_inside) {
      inside_all_planes = true;
    } else {
      // The triangle crosses the boundary of the face's field: clip it to the field first, so that a corner beside or
      // behind the camera never reaches the projection.
      std::array<Vec3, 8> poly_a, poly_b;
      int n = 3;
      std::copy(s.v.begin(), s.v.end(), poly_a.begin());
      for (int k = 0; k < 4 && n > 0; ++k) {
        n = clip_polygon(poly_a.data(), n, face.bound_planes[k], poly_b.data());
        std::swap(poly_a, poly_b);
      }
      if (n == 0) return false;
      for (int i = 0; i < n; ++i) {
        if (!(face.axis_coordinate(poly_a[i]) > 1e-12f * poly_a[i].norm())) {
          whole_face = true;  // the triangle runs through the camera centre's plane here: test the whole field
          break;
        }
        include(poly_a[i]);
      }
    }
  }
  if (inside_all_planes) {
    for (int k = 0; k < 3; ++k) {
      if (!(face.axis_coordinate(s.v[k]) > 0.f)) {
        whole_face = true;
        break;
      }
      include(s.v[k]);
    }
  }
  if (whole_face) {
    *range = {0, face.cells_p - 1, 0, face.cells_q - 1, -kNoHit, kNoHit, -kNoHit, kNoHit};
    return true;
  }
  if (p_max < face.p0 - kBoxPad || p_min > face.p1 + kBoxPad || q_max < face.q0 - kBoxPad ||
      q_min > face.q1 + kBoxPad)
    return false;
  // Clamped before the cast, so truncation is the floor (std::floor is a libm call on baseline x86-64).
  auto cell = [&](float x, float x0, int cells) {
    return static_cast<int>(std::clamp((x - x0) * face.inv_cell, 0.f, static_cast<float>(cells - 1)));
  };
  p_min -= kBoxPad, p_max += kBoxPad, q_min -= kBoxPad, q_max += kBoxPad;
  *range = {cell(p_min, face.p0, face.cells_p), cell(p_max, face.p0, face.cells_p), cell(q_min, face.q0, face.cells_q),
            cell(q_max, face.q0, face.cells_q), p_min, p_max, q_min, q_max};
  return true;
}

// Whether a ray of the cells lies within the triangle's box. Most triangles of a dense mesh seen at a coarse scale
// are smaller than a pixel and hold no ray at all; this finds them before the edge planes are built.
bool any_ray_in_box(const CubeFace& face, const CellRange& range) {
  const float* p = face.p.data();
  const float* q = face.q.data();
  for (int cq = range.q_lo; cq <= range.q_hi; ++cq) {
    const std::size_t row = static_cast<std::size_t>(cq) * face.cells_p;
    for (uint32_t k = face.cell_start[row + range.p_lo], end = face.cell_start[row + range.p_hi + 1]; k < end; ++k)
      if (p[k] >= range.p_min && p[k] <= range.p_max && q[k] >= range.q_min && q[k] <= range.q_max) return true;
  }
  return false;
}

// Rays along unit d, on the face at (p, q) with sign·d[axis] > 0: N · d has the sign of N[u]·p + N[v]·q +
// N[axis]·sign, so each edge is a line A·p + B·q + C in face coordinates. Both triangles of a shared edge use the
// same plane N and the same (p, q) of each ray, and multiplying by ±1 is exact: a ray on the edge passes for at
// least one of them, so no ray slips between two triangles.
struct EdgeLines {
  float a[3], b[3], c[3];
};

EdgeLines edge_lines(const CubeFace& face, const TriangleSetup& s) {
  EdgeLines e;
  for (int k = 0; k < 3; ++k) {
    const Vec3& n = s.edge_normal[k];
    e.a[k] = s.edge_sign[k] * n[face.u_axis];
    e.b[k] = s.edge_sign[k] * n[face.v_axis];
    e.c[k] = s.edge_sign[k] * (face.sign * n[face.axis]);
  }
  return e;
}

inline void try_hit(const CubeFace& face, const TriangleSetup& s, int32_t triangle, uint32_t k, float* t_best,
                    int32_t* tri_best) {
  const float t = s.plane_offset / (s.normal.x() * face.dx[k] + s.normal.y() * face.dy[k] + s.normal.z() * face.dz[k]);
  if (!(t > kTnearMm) || !(t >= s.t_min_mm && t <= s.t_max_mm)) return;
  if (nearer(t, triangle, t_best[k], tri_best[k])) {
    t_best[k] = t;
    tri_best[k] = triangle;
  }
}

void test_rays(const CubeFace& face, std::size_t slot_offset, const TriangleSetup& s, int32_t triangle,
               const CellRange& range, DepthBuffer* depth) {
  const EdgeLines e = edge_lines(face, s);
  float* t_best = depth->t_mm.data() + slot_offset;
  int32_t* tri_best = depth->triangle.data() + slot_offset;
  const float* p = face.p.data();
  const float* q = face.q.data();
  const __m128 a0 = _mm_set1_ps(e.a[0]), b0 = _mm_set1_ps(e.b[0]), c0 = _mm_set1_ps(e.c[0]);
  const __m128 a1 = _mm_set1_ps(e.a[1]), b1 = _mm_set1_ps(e.b[1]), c1 = _mm_set1_ps(e.c[1]);
  const __m128 a2 = _mm_set1_ps(e.a[2]), b2 = _mm_set1_ps(e.b[2]), c2 = _mm_set1_ps(e.c[2]);
  const __m128 zero = _mm_setzero_ps();
  for (int cq = range.q_lo; cq <= range.q_hi; ++cq) {
    const std::size_t row = static_cast<std::size_t>(cq) * face.cells_p;
    const uint32_t begin = face.cell_start[row + range.p_lo], end = face.cell_start[row + range.p_hi + 1];
    uint32_t k = begin;
    // Four rays at a time for the edge tests (the same products and sums, in the same order, as the scalar tail);
    // the few inside rays then take the scalar depth test.
    for (; k + 4 <= end; k += 4) {
      const __m128 pk = _mm_loadu_ps(p + k), qk = _mm_loadu_ps(q + k);
      const __m128 e0 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(a0, pk), _mm_mul_ps(b0, qk)), c0);
      const __m128 e1 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(a1, pk), _mm_mul_ps(b1, qk)), c1);
      const __m128 e2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(a2, pk), _mm_mul_ps(b2, qk)), c2);
      const __m128 inside =
          _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(e0, zero), _mm_cmpge_ps(e1, zero)), _mm_cmpge_ps(e2, zero));
      int mask = _mm_movemask_ps(inside);
      while (mask) {
        const int lane = __builtin_ctz(mask);
        mask &= mask - 1;
        try_hit(face, s, triangle, k + lane, t_best, tri_best);
      }
    }
    for (; k < end; ++k) {
      if (e.a[0] * p[k] + e.b[0] * q[k] + e.c[0] < 0.f) continue;
      if (e.a[1] * p[k] + e.b[1] * q[k] + e.c[1] < 0.f) continue;
      if (e.a[2] * p[k] + e.b[2] * q[k] + e.c[2] < 0.f) continue;
      try_hit(face, s, triangle, k, t_best, tri_best);
    }
  }
}

}  // namespace

RasterRenderer::RasterRenderer(int threads, int chunk_triangles, double rays_per_cell)
    : threads_(threads), chunk_triangles_(chunk_triangles), rays_per_cell_(rays_per_cell) {
  if (threads < 0) fail("raster: threads " + std::to_string(threads) + " must be >= 0 (0 = every core)");
  if (chunk_triangles < 1) fail("raster: chunk_triangles " + std::to_string(chunk_triangles) + " must be >= 1");
  if (!(rays_per_cell > 0)) fail("raster: rays_per_cell " + std::to_string(rays_per_cell) + " must be > 0");
}

void RasterRenderer::set_mesh(const Mesh& mesh) {
  check_renderable(mesh, "raster");
  Eigen::AlignedBox3f box;
  for (std::size_t k = 0; k < mesh.vertices_mm.size(); ++k) {
    if (!mesh.vertices_mm[k].allFinite()) fail("raster: vertex " + std::to_string(k) + " of the mesh is not finite");
    box.extend(mesh.vertices_mm[k]);
  }
  // Triangles in Morton order of their centroids, so a chunk is a compact patch of surface with a small sphere.
  const Vec3 extent = box.sizes().cwiseMax(1e-6f);
  std::vector<std::pair<uint32_t, uint32_t>> keyed(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    const Vec3 centroid = (mesh.vertices_mm[face[0]] + mesh.vertices_mm[face[1]] + mesh.vertices_mm[face[2]]) / 3.f;
    const Vec3 cell = ((centroid - box.min()).cwiseQuotient(extent) * 1023.f).cwiseMax(0.f).cwiseMin(1023.f);
    const uint32_t code = spread_bits(static_cast<uint32_t>(cell.x())) |
                          (spread_bits(static_cast<uint32_t>(cell.y())) << 1) |
                          (spread_bits(static_cast<uint32_t>(cell.z())) << 2);
    keyed[f] = {code, static_cast<uint32_t>(f)};
  }
  std::sort(keyed.begin(), keyed.end());
  triangle_order_.resize(keyed.size());
  corners_model_mm_.resize(3 * keyed.size());
  corner_ids_.resize(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    triangle_order_[i] = keyed[i].second;
    corner_ids_[i] = mesh.faces[keyed[i].second];
    for (int k = 0; k < 3; ++k) corners_model_mm_[3 * i + k] = mesh.vertices_mm[corner_ids_[i][k]];
  }

  chunks_.clear();
  for (std::size_t first = 0; first < triangle_order_.size(); first += chunk_triangles_) {
    TriangleChunk chunk;
    chunk.first = static_cast<uint32_t>(first);
    chunk.count = static_cast<uint32_t>(std::min<std::size_t>(chunk_triangles_, triangle_order_.size() - first));
    Eigen::AlignedBox3f chunk_box;
    for (uint32_t i = 0; i < chunk.count; ++i)
      for (int k = 0; k < 3; ++k) chunk_box.extend(mesh.vertices_mm[mesh.faces[triangle_order_[first + i]][k]]);
    chunk.centre_model_mm = chunk_box.center();
    float r2 = 0;
    for (uint32_t i = 0; i < chunk.count; ++i)
      for (int k = 0; k < 3; ++k)
        r2 = std::max(r2, (mesh.vertices_mm[mesh.faces[triangle_order_[first + i]][k]] - chunk.centre_model_mm)
                              .squaredNorm());
    chunk.radius_mm = std::sqrt(r2) * (1.f + 1e-5f) + 1e-5f;  // rounding must not cull a corner on the sphere
    chunks_.push_back(chunk);
  }
  mesh_ = &mesh;
}

std::shared_ptr<const PixelBins> RasterRenderer::bins_for(const RayTable& rays) const {
  // Checked on every call, cache hit or not: the fingerprint below reads active[i] for every ray.
  check_ray_table(rays, "raster");
  const std::size_t n = rays.ray_camera.size();
  // A fingerprint, so that a table freed and another built at the same address and size (a new camera or mask),
  // or one rewritten in place, does not reuse the old bins. Every active flag counts, because a new mask may differ
  // from the old in a few pixels; the flags are one byte a pixel and hashed eight at a time. Of the directions a
  // sample suffices: a new camera moves nearly every ray.
  uint64_t fingerprint = 1469598103934665603ull;
  auto mix = [&fingerprint](uint64_t word) { fingerprint = (fingerprint ^ word) * 1099511628211ull; };
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t word;
    std::memcpy(&word, rays.active.data() + i, sizeof word);
    mix(word);
  }
  for (; i < n; ++i) mix(rays.active[i]);
  const std::size_t stride = std::max<std::size_t>(1, n / 4096);
  for (std::size_t k = 0; k < n; k += stride) {
    uint32_t bits[3];
    std::memcpy(bits, rays.ray_camera[k].data(), sizeof bits);
    for (uint32_t b : bits) mix(b);
  }
  // Looked up under the lock; binned outside it, so that threads drawing with tables already binned do not wait.
  auto find = [&]() -> std::shared_ptr<const PixelBins> {
    for (auto it = cache_.begin(); it != cache_.end(); ++it) {
      if (it->rays_data == rays.ray_camera.data() && it->width_px == rays.width_px &&
          it->height_px == rays.height_px && it->fingerprint == fingerprint) {
        CachedBins hit = *it;
        cache_.erase(it);
        cache_.push_back(hit);
        return hit.bins;
      }
    }
    return nullptr;
  };
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (auto hit = find()) return hit;
  }
  auto bins = std::make_shared<const PixelBins>(bin_rays(rays, rays_per_cell_));
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (auto hit = find()) return hit;  // another thread binned the same table meanwhile: keep one copy
  if (cache_.size() >= kMaxCachedTables) cache_.erase(cache_.begin());
  cache_.push_back({rays.ray_camera.data(), rays.width_px, rays.height_px, fingerprint, bins});
  return bins;
}

namespace {

// The cells of the face a sphere can cover (an empty range when it misses the grid). The cube about the sphere must
// lie wholly in front of the face's plane, so that its corners project and their box holds the cube's projection;
// otherwise false: every cell may be covered.
bool sphere_cells(const CubeFace& face, const Vec3& centre, float r, CellRange* range) {
  const float a = face.axis_coordinate(centre);
  if (!(a > 2.f * r)) return false;
  const float near_inv = 1.f / (a - r), far_inv = 1.f / (a + r);
  const float u = centre[face.u_axis], v = centre[face.v_axis];
  // Over the cube's corners p = (u ± r) / (a ± r): the extremes are at the extremes of numerator and denominator.
  const float p_candidates[4] = {(u - r) * near_inv, (u - r) * far_inv, (u + r) * near_inv, (u + r) * far_inv};
  const float q_candidates[4] = {(v - r) * near_inv, (v - r) * far_inv, (v + r) * near_inv, (v + r) * far_inv};
  const float p_min = *std::min_element(p_candidates, p_candidates + 4) - kBoxPad,
              p_max = *std::max_element(p_candidates, p_candidates + 4) + kBoxPad,
              q_min = *std::min_element(q_candidates, q_candidates + 4) - kBoxPad,
              q_max = *std::max_element(q_candidates, q_candidates + 4) + kBoxPad;
  if (p_max < face.p0 || p_min > face.p1 || q_max < face.q0 || q_min > face.q1) {
    *range = {0, -1, 0, -1, p_min, p_max, q_min, q_max};  // no cell
    return true;
  }
  auto cell = [&](float x, float x0, int cells) {
    return static_cast<int>(std::clamp((x - x0) * face.inv_cell, 0.f, static_cast<float>(cells - 1)));
  };
  *range = {cell(p_min, face.p0, face.cells_p), cell(p_max, face.p0, face.cells_p), cell(q_min, face.q0, face.cells_q),
            cell(q_max, face.q0, face.cells_q), p_min, p_max, q_min, q_max};
  return true;
}

// Draws chunks [first, last) into `depth`. A chunk whose sphere reaches no ray of a face skips that face.
void draw_chunks(const std::vector<Vec3>& corners, const std::vector<Eigen::Vector3i>& corner_ids,
                 const std::vector<uint32_t>& order, const PixelBins& bins, const Eigen::Matrix3f& R_camera_model,
                 const Vec3& origin_model_mm, const std::vector<TriangleChunk>& chunks, std::size_t first,
                 std::size_t last, DepthBuffer* depth) {
  for (std::size_t c = first; c < last; ++c) {
    const TriangleChunk& chunk = chunks[c];
    const Vec3 centre = R_camera_model * (chunk.centre_model_mm - origin_model_mm);
    const float r = chunk.radius_mm;
    // Per face: 0 = the chunk's sphere misses the face's rays, 1 = it crosses the boundary of their field, 2 = it
    // lies inside (its corners all project).
    std::array<int, 6> overlap{};
    bool any = false;
    for (int f = 0; f < 6; ++f) {
      const CubeFace& face = bins.faces[f];
      if (face.empty()) continue;
      int state = 2;
      for (const Vec3& n : face.bound_planes) {
        const float distance = n.dot(centre);
        if (distance < -r) {
          state = 0;
          break;
        }
        if (distance < r) state = 1;
      }
      if (state == 2 && face.axis_coordinate(centre) <= r) state = 1;
      CellRange cells;
      if (state > 0 && sphere_cells(face, centre, r, &cells) &&
          (cells.p_hi < cells.p_lo || face.rays_in(cells.p_lo, cells.p_hi, cells.q_lo, cells.q_hi) == 0))
        state = 0;
      overlap[f] = state;
      any = any || state > 0;
    }
    if (!any) continue;
    for (uint32_t i = 0; i < chunk.count; ++i) {
      const uint32_t slot = chunk.first + i, triangle = order[slot];
      TriangleSetup s;
      transform_corners(&corners[3 * slot], R_camera_model, origin_model_mm, &s);
      std::array<CellRange, 6> ranges;
      std::array<int, 6> faces_with_rays;
      int face_count = 0;
      for (int f = 0; f < 6; ++f) {
        if (!overlap[f]) continue;
        if (!cell_range(bins.faces[f], s, overlap[f] == 2, &ranges[face_count])) continue;
        if (!any_ray_in_box(bins.faces[f], ranges[face_count])) continue;
        faces_with_rays[face_count++] = f;
      }
      if (face_count == 0 || !setup_triangle(corner_ids[slot], &s)) continue;
      for (int k = 0; k < face_count; ++k) {
        const int f = faces_with_rays[k];
        test_rays(bins.faces[f], bins.first_slot[f], s, static_cast<int32_t>(triangle), ranges[k], depth);
      }
    }
  }
}

template <class T>
T* output_buffer(bool wanted, int rows, int cols, int type, cv::Mat* mat) {
  if (!wanted) return nullptr;
  mat->create(rows, cols, type);
  return reinterpret_cast<T*>(mat->ptr());
}

}  // namespace

void RasterRenderer::render(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, unsigned outputs,
                            RenderResult* result) const {
  if (!mesh_) fail("raster: render() called before set_mesh()");
  const std::shared_ptr<const PixelBins> bins_ptr = bins_for(rays);
  const PixelBins& bins = *bins_ptr;
  const Mesh& mesh = *mesh_;

  const std::size_t slots = bins.binned_rays;

  const Eigen::Matrix3f R_model_camera = T_model_camera.linear().cast<float>();
  const Eigen::Matrix3f R_camera_model = R_model_camera.transpose();
  const Vec3 origin_model_mm = T_model_camera.translation().cast<float>();

  const std::size_t chunk_total = chunks_.size();
  thread_local DepthBuffer depth;
  depth.reset(bins);
  const int team = omp_get_level() == 0 ? (threads_ > 0 ? threads_ : omp_get_max_threads()) : 1;
  if (team <= 1) {
    draw_chunks(corners_model_mm_, corner_ids_, triangle_order_, bins, R_camera_model, origin_model_mm, chunks_, 0,
                chunk_total, &depth);
  } else {
    // Each thread draws a share of the chunks into its own buffer; the buffers are then merged by the same nearer()
    // rule, so the image is the one a single thread draws.
    std::vector<DepthBuffer> partial(team);
#pragma omp parallel num_threads(team)
    {
      const int t = omp_get_thread_num(), n = omp_get_num_threads();
      partial[t].reset(bins);
      draw_chunks(corners_model_mm_, corner_ids_, triangle_order_, bins, R_camera_model, origin_model_mm, chunks_,
                  chunk_total * t / n, chunk_total * (t + 1) / n, &partial[t]);
    }
    for (const DepthBuffer& part : partial) {
      if (part.t_mm.size() != slots) continue;  // a thread of the team that never ran
      for (std::size_t k = 0; k < slots; ++k)
        if (part.triangle[k] >= 0 && nearer(part.t_mm[k], part.triangle[k], depth.t_mm[k], depth.triangle[k])) {
          depth.t_mm[k] = part.t_mm[k];
          depth.triangle[k] = part.triangle[k];
        }
    }
  }

  const int rows = rays.height_px, cols = rays.width_px;
  float* out_depth = output_buffer<float>(outputs & kRenderDepth, rows, cols, CV_32F, &result->depth_mm);
  int32_t* out_primitive =
      output_buffer<int32_t>(outputs & kRenderPrimitive, rows, cols, CV_32S, &result->primitive_id);
  Vec3* out_normals = output_buffer<Vec3>(outputs & kRenderNormals, rows, cols, CV_32FC3, &result->normals_camera);
  float* out_shading = output_buffer<float>(outputs & kRenderShading, rows, cols, CV_32F, &result->shading);
  Vec3* out_hit = output_buffer<Vec3>(outputs & kRenderHitPoint, rows, cols, CV_32FC3, &result->hit_point_model);
  const std::size_t pixels = static_cast<std::size_t>(rows) * cols;
  if (out_depth) std::fill_n(out_depth, pixels, 0.f);
  if (out_primitive) std::fill_n(out_primitive, pixels, -1);
  if (out_normals) std::fill_n(out_normals, pixels, Vec3::Zero());
  if (out_shading) std::fill_n(out_shading, pixels, 0.f);
  if (out_hit) std::fill_n(out_hit, pixels, Vec3::Zero());

  for (int f = 0; f < 6; ++f) {
    const CubeFace& face = bins.faces[f];
    for (std::size_t k = 0; k < face.pixel.size(); ++k) {
      const int32_t triangle = depth.triangle[bins.first_slot[f] + k];
      if (triangle < 0) continue;
      const float t = depth.t_mm[bins.first_slot[f] + k];
      const std::size_t i = face.pixel[k];
      const Vec3 d(face.dx[k], face.dy[k], face.dz[k]);
      if (out_depth) out_depth[i] = t * d.z();
      if (out_primitive) out_primitive[i] = triangle;
      if (out_normals || out_shading) {
        const Eigen::Vector3i& tri = mesh.faces[triangle];
        const Vec3 n_model = (mesh.vertices_mm[tri[1]] - mesh.vertices_mm[tri[0]])
                                 .cross(mesh.vertices_mm[tri[2]] - mesh.vertices_mm[tri[0]]);
        Vec3 n_camera = (R_camera_model * n_model).normalized();
        float cos_ray_normal = n_camera.dot(d);
        if (cos_ray_normal > 0.f) {  // the camera may see either side: the normal faces the camera
          n_camera = -n_camera;
        } else {
          cos_ray_normal = -cos_ray_normal;
        }
        if (out_normals) out_normals[i] = n_camera;
        if (out_shading) out_shading[i] = 0.1f + 0.9f * std::min(cos_ray_normal, 1.f);
      }
      if (out_hit) out_hit[i] = origin_model_mm + t * (R_model_camera * d);
    }
  }
}

}  // namespace c3reg
