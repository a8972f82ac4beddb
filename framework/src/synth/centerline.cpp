// Centreline estimation for tubular meshes, centreline files and polyline resampling (see c3reg/synth/centerline.h).
#include "c3reg/synth/centerline.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "c3reg/error.h"

namespace c3reg::synth {
namespace {

using Vec3 = Eigen::Vector3d;

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

// Mesh connectivity needed here: unique edges with their face counts.
struct Edges {
  std::vector<std::pair<int, int>> unique;  // a < b
  std::vector<int> face_count;
};

Edges collect_edges(const Mesh& mesh) {
  std::vector<uint64_t> keys;
  keys.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces)
    for (int e = 0; e < 3; ++e) keys.push_back(edge_key(f[e], f[(e + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  Edges edges;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    edges.unique.emplace_back(static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu));
    edges.face_count.push_back(static_cast<int>(j - i));
    i = j;
  }
  return edges;
}

struct BoundaryLoop {
  std::vector<int> vertices;
  double perimeter = 0;
  Vec3 centroid = Vec3::Zero();  // perimeter-weighted, so uneven vertex spacing does not pull it
};

std::vector<BoundaryLoop> boundary_loops(const std::vector<Vec3>& v, const Edges& edges) {
  DisjointSets sets(v.size());
  for (std::size_t e = 0; e < edges.unique.size(); ++e)
    if (edges.face_count[e] == 1) sets.unite(edges.unique[e].first, edges.unique[e].second);
  std::unordered_map<int, BoundaryLoop> by_root;
  std::vector<char> seen(v.size(), 0);
  for (std::size_t e = 0; e < edges.unique.size(); ++e) {
    if (edges.face_count[e] != 1) continue;
    const auto [a, b] = edges.unique[e];
    BoundaryLoop& loop = by_root[sets.find(a)];
    const double length = (v[a] - v[b]).norm();
    loop.perimeter += length;
    loop.centroid += length * 0.5 * (v[a] + v[b]);
    for (int x : {a, b})
      if (!seen[x]) {
        seen[x] = 1;
        loop.vertices.push_back(x);
      }
  }
  std::vector<BoundaryLoop> loops;
  for (auto& [root, loop] : by_root) {
    if (loop.perimeter > 0) loop.centroid /= loop.perimeter;
    loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(),
            [](const BoundaryLoop& a, const BoundaryLoop& b) { return a.perimeter > b.perimeter; });
  return loops;
}

// Multi-source Dijkstra along mesh edges: approximate geodesic distance from the sources.
std::vector<double> edge_geodesic(const std::vector<Vec3>& v, const Edges& edges, const std::vector<int>& sources) {
  std::vector<int> offset(v.size() + 1, 0);
  for (const auto& [a, b] : edges.unique) ++offset[a + 1], ++offset[b + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> neighbour(offset.back()), fill(offset.begin(), offset.end() - 1);
  for (const auto& [a, b] : edges.unique) neighbour[fill[a]++] = b, neighbour[fill[b]++] = a;

  std::vector<double> dist(v.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int s : sources) dist[s] = 0, queue.emplace(0.0, s);
  while (!queue.empty()) {
    const auto [d, a] = queue.top();
    queue.pop();
    if (d > dist[a]) continue;
    for (int k = offset[a]; k < offset[a + 1]; ++k) {
      const int b = neighbour[k];
      const double nd = d + (v[a] - v[b]).norm();
      if (nd < dist[b]) dist[b] = nd, queue.emplace(nd, b);
    }
  }
  return dist;
}

// Gaussian smoothing along the polyline (sigma in points); the two end points stay where they are.
std::vector<Vec3> smooth(const std::vector<Vec3>& p, double sigma_points) {
  if (sigma_points <= 0.3 || p.size() < 3) return p;
  const int half = static_cast<int>(std::ceil(3 * sigma_points));
  std::vector<Vec3> out(p);
  const int n = static_cast<int>(p.size());
  for (int i = 1; i + 1 < n; ++i) {
    Vec3 sum = Vec3::Zero();
    double weight = 0;
    // A symmetric window clipped at the ends keeps the ends from being dragged inwards.
    const int h = std::min({half, i, n - 1 - i});
    for (int k = -h; k <= h; ++k) {
      const double w = std::exp(-0.5 * k * k / (sigma_points * sigma_points));
      sum += w * p[i + k];
      weight += w;
    }
    out[i] = sum / weight;
  }
  return out;
}

std::vector<Vec3> tangents(const std::vector<Vec3>& p, int span_points) {
  const int n = static_cast<int>(p.size());
  std::vector<Vec3> t(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 d = p[std::min(n - 1, i + span_points)] - p[std::max(0, i - span_points)];
    t[i] = d.norm() > 0 ? d.normalized() : Vec3::UnitZ();
  }
  return t;
}

// Faces bucketed by centroid in a dense voxel grid, so a slice visits only the faces near its plane.
class FaceGrid {
 public:
  FaceGrid(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& faces, double cell) : cell_(cell) {
    lo_ = v.front();
    Vec3 hi = v.front();
    for (const Vec3& p : v) lo_ = lo_.cwiseMin(p), hi = hi.cwiseMax(p);
    for (int a = 0; a < 3; ++a) size_[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo_[a]) / cell)) + 1);
    std::vector<int> cell_of(faces.size());
    start_.assign(static_cast<std::size_t>(size_[0]) * size_[1] * size_[2] + 1, 0);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Vec3 c = (v[faces[f][0]] + v[faces[f][1]] + v[faces[f][2]]) / 3.0;
      for (int k = 0; k < 3; ++k) extent_ = std::max(extent_, (v[faces[f][k]] - c).norm());
      cell_of[f] = index(coord(c, 0), coord(c, 1), coord(c, 2));
      ++start_[cell_of[f] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    face_.resize(faces.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t f = 0; f < faces.size(); ++f) face_[fill[cell_of[f]]++] = static_cast<int>(f);
  }

  // Faces whose cell may hold part of the plane (point, normal) within `reach` of the point.
  void near_plane(const Vec3& point, const Vec3& normal, double reach, std::vector<int>& out) const {
    const double slab = 0.5 * std::sqrt(3.0) * cell_ + extent_;
    visit(point, reach, out, [&](const Vec3& d) { return std::abs(d.dot(normal)) <= slab; });
  }

 private:
  template <class Keep>
  void visit(const Vec3& point, double reach, std::vector<int>& out, Keep keep) const {
    out.clear();
    const double ball = reach + 0.5 * std::sqrt(3.0) * cell_ + extent_;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = coord(point - Vec3::Constant(reach), a);
      hi[a] = coord(point + Vec3::Constant(reach), a);
    }
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) {
          const Vec3 d = lo_ + cell_ * Vec3(x + 0.5, y + 0.5, z + 0.5) - point;  // from the point to the cell centre
          if (d.squaredNorm() > ball * ball || !keep(d)) continue;
          const int c = index(x, y, z);
          out.insert(out.end(), face_.begin() + start_[c], face_.begin() + start_[c + 1]);
        }
  }

  int coord(const Vec3& p, int axis) const {
    return std::clamp(static_cast<int>(std::floor((p[axis] - lo_[axis]) / cell_)), 0, size_[axis] - 1);
  }
  int index(int x, int y, int z) const { return (z * size_[1] + y) * size_[0] + x; }

  double cell_;
  Vec3 lo_;
  int size_[3];
  double extent_ = 0;  // largest centroid-to-corner distance of any face
  std::vector<int> start_, face_;
};

struct Slice {
  bool closed = false;
  Vec3 centroid = Vec3::Zero();  // contour-length weighted
};

// Cross-section of the mesh by the plane through `point` with normal `normal`: the contour loop nearest to the
// point (which, for a point inside the tube, is the loop around it, not another stretch of a curved tube).
Slice slice_at(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& faces, const FaceGrid& grid,
               const Vec3& point, const Vec3& normal, double reach, std::vector<int>& candidates) {
  grid.near_plane(point, normal, reach, candidates);
  auto signed_distance = [&](int i) { return (v[i] - point).dot(normal); };
  std::unordered_map<uint64_t, int> crossing;  // crossed edge -> contour point index
  std::vector<Vec3> crossing_point;
  std::vector<int> crossing_uses;
  std::vector<std::pair<int, int>> segments;
  auto point_on = [&](int a, int b, double da, double db) {
    const auto [it, inserted] = crossing.emplace(edge_key(a, b), static_cast<int>(crossing_point.size()));
    if (inserted) {
      const double w = da / (da - db);
      crossing_point.push_back(v[a] + w * (v[b] - v[a]));
      crossing_uses.push_back(0);
    }
    ++crossing_uses[it->second];
    return it->second;
  };
  for (int f : candidates) {
    const Eigen::Vector3i& face = faces[f];
    const double d[3] = {signed_distance(face[0]), signed_distance(face[1]), signed_distance(face[2])};
    const bool side[3] = {d[0] >= 0, d[1] >= 0, d[2] >= 0};
    if (side[0] == side[1] && side[1] == side[2]) continue;
    int ends[2], k = 0;
    for (int e = 0; e < 3; ++e) {
      const int n = (e + 1) % 3;
      if (side[e] != side[n]) ends[k++] = point_on(face[e], face[n], d[e], d[n]);
    }
    segments.emplace_back(ends[0], ends[1]);
  }
  Slice slice;
  if (segments.empty()) return slice;
  DisjointSets sets(crossing_point.size());
  for (const auto& [a, b] : segments) sets.unite(a, b);
  int best_root = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < crossing_point.size(); ++i) {
    const double d = (crossing_point[i] - point).squaredNorm();
    if (d < best) best = d, best_root = sets.find(static_cast<int>(i));
  }
  double length = 0;
  for (const auto& [a, b] : segments) {
    if (sets.find(a) != best_root) continue;
    const double l = (crossing_point[a] - crossing_point[b]).norm();
    length += l;
    slice.centroid += l * 0.5 * (crossing_point[a] + crossing_point[b]);
  }
  if (length <= 0) return slice;
  slice.centroid /= length;
  // A loop: every crossed edge is shared by two segments. Beyond `reach` the contour is cut, and open too.
  slice.closed = true;
  for (std::size_t i = 0; i < crossing_point.size(); ++i)
    if (sets.find(static_cast<int>(i)) == best_root) slice.closed = slice.closed && crossing_uses[i] == 2;
  return slice;
}

double median(std::vector<double> x) {
  if (x.empty()) return 0;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

}  // namespace

double polyline_length(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::vector<Vec3> resample_polyline(const std::vector<Vec3>& points, double spacing_mm) {
  if (points.empty()) fail("resample_polyline: empty polyline");
  if (!(spacing_mm > 0)) fail("resample_polyline: spacing_mm = " + std::to_string(spacing_mm) + ": must be > 0");
  const double length = polyline_length(points);
  if (length <= 0) return {points.front()};
  const int intervals = std::max(1, static_cast<int>(std::lround(length / spacing_mm)));
  std::vector<Vec3> out;
  out.reserve(intervals + 1);
  out.push_back(points.front());
  std::size_t segment = 1;
  double segment_start = 0;  // arc length at points[segment - 1]
  for (int k = 1; k < intervals; ++k) {
    const double target = length * k / intervals;
    while (segment + 1 < points.size() && segment_start + (points[segment] - points[segment - 1]).norm() < target) {
      segment_start += (points[segment] - points[segment - 1]).norm();
      ++segment;
    }
    const double l = (points[segment] - points[segment - 1]).norm();
    const double w = l > 0 ? std::clamp((target - segment_start) / l, 0.0, 1.0) : 0.0;
    out.push_back(points[segment - 1] + w * (points[segment] - points[segment - 1]));
  }
  out.push_back(points.back());
  return out;
}

double mean_distance_to_polyline(const std::vector<Vec3>& points, const std::vector<Vec3>& polyline) {
  if (points.empty() || polyline.empty()) fail("mean_distance_to_polyline: empty input");
  double sum = 0;
  for (const Vec3& p : points) {
    double best = (p - polyline.front()).squaredNorm();
    for (std::size_t i = 1; i < polyline.size(); ++i) {
      const Vec3 a = polyline[i - 1], ab = polyline[i] - a;
      const double l2 = ab.squaredNorm();
      const double w = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + w * ab - p).squaredNorm());
    }
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(points.size());
}

std::vector<Vec3> read_centerline(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail("cannot open centreline file '" + path + "'");
  std::vector<Vec3> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    Vec3 p;
    std::string extra;
    if (!(fields >> p.x() >> p.y() >> p.z()) || (fields >> extra) || !p.allFinite())
      fail_at(path, number, "expected three numbers 'x y z', got '" + line + "'");
    points.push_back(p);
  }
  if (points.size() < 2) fail(path + ": a centreline needs at least two points, found " + std::to_string(points.size()));
  return points;
}

std::vector<Vec3> estimate_centerline(const Mesh& tube, double spacing_mm) {
  if (tube.vertices_mm.empty() || tube.faces.empty()) fail("estimate_centerline: the mesh is empty");
  if (!(spacing_mm > 0)) fail("estimate_centerline: spacing_mm = " + std::to_string(spacing_mm) + ": must be > 0");
  std::vector<Vec3> v(tube.vertices_mm.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = tube.vertices_mm[i].cast<double>();
  const Edges edges = collect_edges(tube);
  const std::vector<BoundaryLoop> loops = boundary_loops(v, edges);

  // Start from the largest open end; a closed surface starts from the vertex farthest (along the surface) from
  // an arbitrary one, which lies at an end of a tube.
  std::vector<int> sources;
  if (!loops.empty()) {
    sources = loops.front().vertices;
  } else {
    const std::vector<double> d0 = edge_geodesic(v, edges, {0});
    int far = 0;
    for (std::size_t i = 0; i < d0.size(); ++i)
      if (std::isfinite(d0[i]) && d0[i] > d0[far]) far = static_cast<int>(i);
    sources = {far};
  }
  const std::vector<double> geodesic = edge_geodesic(v, edges, sources);
  double max_geodesic = 0;
  for (double d : geodesic)
    if (std::isfinite(d)) max_geodesic = std::max(max_geodesic, d);

  // First guess: centroids of geodesic level sets (bands of vertices equally far from the start).
  std::vector<double> edge_length;
  for (const auto& [a, b] : edges.unique) edge_length.push_back((v[a] - v[b]).norm());
  const double band = std::max(spacing_mm, 2.0 * median(edge_length));
  const int bands = std::max(1, static_cast<int>(std::ceil(max_geodesic / band)));
  std::vector<Vec3> band_sum(bands, Vec3::Zero());
  std::vector<int> band_count(bands, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(geodesic[i])) continue;
    const int b = std::min(bands - 1, static_cast<int>(geodesic[i] / band));
    band_sum[b] += v[i];
    ++band_count[b];
  }
  std::vector<Vec3> guess;
  if (!loops.empty()) guess.push_back(loops.front().centroid);
  for (int b = 0; b < bands; ++b)
    if (band_count[b] > 0) guess.push_back(band_sum[b] / band_count[b]);
  if (guess.size() < 3) fail("estimate_centerline: the mesh does not look like a tube (too short along its surface)");

  // The far end: the other big open end, if there is one where the geodesic distance is largest.
  const BoundaryLoop* far_end = nullptr;
  for (std::size_t k = 1; k < loops.size() && !far_end; ++k) {
    double mean = 0;
    for (int x : loops[k].vertices) mean += geodesic[x];
    mean /= static_cast<double>(loops[k].vertices.size());
    if (mean > 0.8 * max_geodesic) far_end = &loops[k];
  }
  if (far_end) guess.push_back(far_end->centroid);

  // Scale-free lengths: the typical lumen radius from the guess (distance of band vertices to their centroid).
  std::vector<double> radii;
  for (std::size_t i = 0; i < v.size(); i += std::max<std::size_t>(1, v.size() / 20000)) {
    if (!std::isfinite(geodesic[i])) continue;
    const int b = std::min(bands - 1, static_cast<int>(geodesic[i] / band));
    radii.push_back((v[i] - band_sum[b] / band_count[b]).norm());
  }
  const double radius = median(radii);
  // Slices every 5 % of a radius at most: closer ones would see the same section. Strong smoothing (half a
  // radius) because a real colon's section centroids wander with its haustra, and the wander would otherwise tilt
  // the next pass's slicing planes and grow.
  const double step = std::max(spacing_mm, 0.05 * radius);
  const int tangent_span = std::max(1, static_cast<int>(std::lround(0.5 * radius / step)));
  const double sigma_points = 0.5 * radius / step;

  std::vector<Vec3> line = resample_polyline(smooth(resample_polyline(guess, step), 2 * sigma_points), step);
  const FaceGrid grid(v, tube.faces, radius / 5.0);
  std::vector<int> candidates;
  for (int pass = 0; pass < 4; ++pass) {
    const std::vector<Vec3> t = tangents(line, tangent_span);
    std::vector<Vec3> refined;
    refined.push_back(line.front());
    for (std::size_t k = 1; k + 1 < line.size(); ++k) {
      // An open contour means the plane runs out of the mesh (an end cut obliquely, or a hole): skip it.
      const Slice s = slice_at(v, tube.faces, grid, line[k], t[k], 3.0 * radius, candidates);
      // Keep the points in order along the tube, so that no zig-zag survives into the next pass.
      if (s.closed && (s.centroid - refined.back()).dot(t[k]) > 0) refined.push_back(s.centroid);
    }
    refined.push_back(line.back());
    if (refined.size() < 3) fail("estimate_centerline: no closed cross-section found; is the mesh a tube?");
    line = resample_polyline(smooth(resample_polyline(refined, step), sigma_points), step);
  }
  return resample_polyline(line, spacing_mm);
}

}  // namespace c3reg::synth
