// `c3reg export colmap|nerfstudio`: the conventions in closed form, then the command on the synthetic sequence's
// ground truth, read back as COLMAP and nerfstudio would read it: the exported poses turned back equal pose.txt,
// the phantom's own vertices projected through the exported camera land where the exported depth says (none in
// front of it), and every sampled surface point lies on that depth where its observation says.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "c3reg/c3vd_codec.h"
#include "c3reg/export/camera_conventions.h"
#include "c3reg/export/training_export.h"
#include "c3reg/gt/pose_file.h"
#include "c3reg/gt/rendergt.h"
#include "c3reg/mesh.h"
#include "c3reg/transform.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 300;
  return T;
}

// The data lines of a COLMAP text file (comments dropped; images.txt's empty POINTS2D lines kept).
std::vector<std::string> colmap_lines(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (line.empty() || line[0] != '#') lines.push_back(line);
  return lines;
}

// A pinhole camera in COLMAP's convention: pixel centres at +0.5.
struct ColmapCamera {
  int w = 0, h = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Vector2d project(const Eigen::Vector3d& X) const { return {fx * X.x() / X.z() + cx, fy * X.y() / X.z() + cy}; }
};

// Exported depth (C3VD encoding, mm) bilinear at COLMAP pixel p, where the four neighbours hold a surface and agree
// within 2 % (a smooth surface); NaN elsewhere.
double smooth_depth_at(const cv::Mat& depth_mm, const Eigen::Vector2d& p_colmap) {
  const double x = p_colmap.x() - 0.5, y = p_colmap.y() - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= depth_mm.cols || y0 + 1 >= depth_mm.rows) return NAN;
  const double d[4] = {depth_mm.at<float>(y0, x0), depth_mm.at<float>(y0, x0 + 1), depth_mm.at<float>(y0 + 1, x0),
                       depth_mm.at<float>(y0 + 1, x0 + 1)};
  const double lo = std::min({d[0], d[1], d[2], d[3]}), hi = std::max({d[0], d[1], d[2], d[3]});
  if (!(lo > 0) || hi > 1.02 * lo || hi >= c3reg::kC3vdDepthFullScaleMm) return NAN;
  const double ax = x - x0, ay = y - y0;
  return (1 - ay) * ((1 - ax) * d[0] + ax * d[1]) + ay * ((1 - ax) * d[2] + ax * d[3]);
}

// The ground truth of the small sequence's first frames, rendered once per test process.
std::string rendered_gt(int frames) {
  static std::string dir;
  if (dir.empty()) {
    const std::string seq = c3reg_test::small_sequence_dir();
    dir = c3reg_test::scratch_dir("export_gt") + "/gt";
    const auto r = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --transform " + seq + "/gt.yaml --quiet --out " +
                                         dir + " --set sequence.num_frames=" + std::to_string(frames));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  return dir;
}

}  // namespace

TEST_CASE("export: COLMAP's world-to-camera pose and nerfstudio's OpenGL camera-to-world, in closed form", "[export]") {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Isometry3d T_world_camera = random_pose(rng);
    const c3reg::ColmapPose p = c3reg::colmap_pose(T_world_camera);
    CHECK(p.q_camera_world.w() >= 0);
    CHECK(std::abs(p.q_camera_world.norm() - 1) < 1e-12);
    // A point in front of the camera: COLMAP's R X + t gives its camera coordinates.
    const Eigen::Vector3d X_camera(3, -2, 40), X_world = T_world_camera * X_camera;
    CHECK((p.q_camera_world.toRotationMatrix() * X_world + p.t_camera_world - X_camera).norm() < 1e-9);
    // nerfstudio: the same point is in front of the OpenGL camera (-z), above it when c3reg says y < 0; metres.
    const Eigen::Matrix4d m = c3reg::nerfstudio_transform_matrix(T_world_camera);
    const Eigen::Vector4d X_gl = m.inverse() * Eigen::Vector4d(X_world.x() / 1000, X_world.y() / 1000, X_world.z() / 1000, 1);
    CHECK((X_gl.head<3>() * 1000 - Eigen::Vector3d(3, 2, -40)).norm() < 1e-9);
    CHECK((m.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(m.topLeftCorner<3, 3>().determinant() == Approx(1).epsilon(1e-12));
  }
  const c3reg::PinholeIntrinsics k = c3reg::PinholeIntrinsics::from_horizontal_fov(90, 640, 512);
  const std::array<double, 4> params = c3reg::colmap_pinhole_params(k);
  CHECK(params[2] == 320);  // the image's middle: c3reg's 319.5 is the centre of a pixel, COLMAP's 320 its corner
  CHECK(params[3] == 256);
}

TEST_CASE("c3reg export colmap: poses, camera, depth and points read back as COLMAP reads them", "[export]") {
  const std::string gt = rendered_gt(3);
  c3reg_test::TempDir dir("export_colmap");
  const std::string out = dir / "colmap";
  const auto r = c3reg_test::run_c3reg("export colmap " + gt + " --fov 110 --size 201x161 --points 5000 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("wrote " + out + ": 3 frames"));
  for (const char* name : {"images/0002.png", "depth/0002.png", "masks/0002.png.png", "sparse/0/cameras.txt",
                           "sparse/0/images.txt", "sparse/0/points3D.txt", "export.yaml"}) {
    INFO(name);
    CHECK(fs::exists(out + "/" + name));
  }

  const std::vector<std::string> cameras = colmap_lines(out + "/sparse/0/cameras.txt");
  REQUIRE(cameras.size() == 1);
  std::istringstream cs(cameras[0]);
  int camera_id = 0;
  std::string model;
  ColmapCamera K;
  cs >> camera_id >> model >> K.w >> K.h >> K.fx >> K.fy >> K.cx >> K.cy;
  CHECK(camera_id == 1);
  CHECK(model == "PINHOLE");
  CHECK((K.w == 201 && K.h == 161));
  CHECK(K.fx == Approx(100.5 / std::tan(55 * M_PI / 180)).epsilon(1e-12));
  CHECK(K.fy == K.fx);
  CHECK(K.cx == 100.5);  // the middle of a 201-px row in COLMAP's convention
  CHECK(K.cy == 80.5);

  // images.txt turned back into camera-to-world equals rendergt's pose.txt.
  const std::vector<Eigen::Isometry3d> poses = c3reg::gt::read_c3vd_pose_file(gt + "/pose.txt");
  const std::vector<std::string> images = colmap_lines(out + "/sparse/0/images.txt");
  REQUIRE(images.size() == 2 * poses.size());
  std::vector<Eigen::Isometry3d> T_camera_world(poses.size());
  std::vector<std::vector<std::pair<Eigen::Vector2d, long>>> observations(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    std::istringstream is(images[2 * i]);
    int id = 0, cam = 0;
    double qw, qx, qy, qz, tx, ty, tz;
    std::string name;
    is >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> cam >> name;
    CHECK(id == static_cast<int>(i) + 1);
    CHECK(name == c3reg::export_frame_name(static_cast<int>(i)));
    T_camera_world[i].linear() = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
    T_camera_world[i].translation() = Eigen::Vector3d(tx, ty, tz);
    CHECK((T_camera_world[i].inverse().matrix() - poses[i].matrix()).cwiseAbs().maxCoeff() < 1e-9);
    std::istringstream ps(images[2 * i + 1]);
    double x, y;
    long pid;
    while (ps >> x >> y >> pid) observations[i].push_back({Eigen::Vector2d(x, y), pid});
  }

  std::vector<cv::Mat> depth;
  for (std::size_t i = 0; i < poses.size(); ++i)
    depth.push_back(c3reg::read_depth_frame(out + "/depth/" + c3reg::export_frame_name(static_cast<int>(i)), 201, 161));
  // C3VD's clipped code (100 mm or further) is no surface in the export, not a wall at 100 mm.
  int clipped_in_render = 0, clipped_in_export = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat rendered = cv::imread(gt + "/" + c3reg::gt::frame_file_name(static_cast<int>(i), "depth.tiff"), cv::IMREAD_UNCHANGED);
    const cv::Mat exported = cv::imread(out + "/depth/" + c3reg::export_frame_name(static_cast<int>(i)), cv::IMREAD_UNCHANGED);
    clipped_in_render += cv::countNonZero(rendered == 65535);
    clipped_in_export += cv::countNonZero(exported == 65535);
  }
  REQUIRE(clipped_in_render > 0);  // the phantom's far lumen, beyond 100 mm
  CHECK(clipped_in_export == 0);
  const cv::Mat mask = cv::imread(out + "/masks/0000.png.png", cv::IMREAD_UNCHANGED);
  REQUIRE(mask.size() == cv::Size(201, 161));

  // Every 3D point projects onto its one observation, and lies at the exported depth there.
  const std::vector<std::string> points = colmap_lines(out + "/sparse/0/points3D.txt");
  CHECK(points.size() > 1000);
  CHECK(points.size() <= 5000);
  long observed = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) observed += static_cast<long>(observations[i].size());
  CHECK(observed == static_cast<long>(points.size()));
  double worst_px = 0, worst_depth = 0;
  for (const std::string& line : points) {
    std::istringstream ps(line);
    long id;
    double X, Y, Z, error;
    int R, G, B, image_id, index;
    ps >> id >> X >> Y >> Z >> R >> G >> B >> error >> image_id >> index;
    REQUIRE((image_id >= 1 && image_id <= static_cast<int>(poses.size())));
    const auto& obs = observations[static_cast<std::size_t>(image_id - 1)];
    REQUIRE((index >= 0 && index < static_cast<int>(obs.size())));
    CHECK(obs[static_cast<std::size_t>(index)].second == id);
    const Eigen::Vector3d X_camera = T_camera_world[static_cast<std::size_t>(image_id - 1)] * Eigen::Vector3d(X, Y, Z);
    const Eigen::Vector2d p = K.project(X_camera);
    worst_px = std::max(worst_px, (p - obs[static_cast<std::size_t>(index)].first).norm());
    const int u = static_cast<int>(std::lround(p.x() - 0.5)), v = static_cast<int>(std::lround(p.y() - 0.5));
    REQUIRE(mask.at<uint8_t>(v, u) != 0);
    worst_depth = std::max(worst_depth, std::abs(depth[static_cast<std::size_t>(image_id - 1)].at<float>(v, u) - X_camera.z()));
  }
  CHECK(worst_px < 1e-6);
  CHECK(worst_depth < 2e-3);  // C3VD's depth code is 1.5 µm

  // The phantom's own vertices (the rendered mesh: pose.txt's world is its frame) through the exported camera: where
  // the exported depth is smooth, a vertex lies on it (within 1 %) or behind it. Only a fold's tip that falls
  // between pixel centres, whose four neighbours all see the wall behind, may lie in front. With the principal point
  // half a pixel off (c3reg's convention instead of COLMAP's), the vertices would sit measurably off the depth.
  const c3reg::Mesh mesh = c3reg::load_obj(c3reg_test::fixture_phantom_path());
  auto residuals = [&](const Eigen::Vector2d& shift_px, int* in_front) {
    std::vector<double> out;
    *in_front = 0;
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (const Eigen::Vector3f& vertex : mesh.vertices_mm) {
        const Eigen::Vector3d X_camera = T_camera_world[i] * vertex.cast<double>();
        if (X_camera.z() < 1) continue;
        const Eigen::Vector2d p = K.project(X_camera) + shift_px;
        const double d = smooth_depth_at(depth[i], p);
        if (!std::isfinite(d) || !mask.at<uint8_t>(static_cast<int>(p.y() - 0.5), static_cast<int>(p.x() - 0.5))) continue;
        if (std::abs(X_camera.z() - d) < 0.01 * d) out.push_back(std::abs(X_camera.z() - d) / d);
        else if (X_camera.z() < 0.98 * d) ++*in_front;
      }
    std::sort(out.begin(), out.end());
    return out;
  };
  int in_front = 0, ignored = 0;
  const std::vector<double> on = residuals(Eigen::Vector2d::Zero(), &in_front);
  const std::vector<double> off_x = residuals(Eigen::Vector2d(0.5, 0), &ignored);
  const std::vector<double> off_y = residuals(Eigen::Vector2d(0, 0.5), &ignored);
  REQUIRE(on.size() > 500);
  REQUIRE((off_x.size() > 500 && off_y.size() > 500));
  const double median = on[on.size() / 2], median_x = off_x[off_x.size() / 2], median_y = off_y[off_y.size() / 2];
  INFO(on.size() << " vertices on the exported depth (median relative residual " << median << "; half a pixel off: "
                 << median_x << " in x, " << median_y << " in y), " << in_front << " in front of it");
  CHECK(in_front <= static_cast<int>(on.size() / 1000));
  CHECK(median < 0.5 * median_x);
  CHECK(median < 0.5 * median_y);
}

TEST_CASE("c3reg export nerfstudio: OpenGL camera-to-world in metres, depth and the point cloud agree", "[export]") {
  const std::string gt = rendered_gt(3);
  c3reg_test::TempDir dir("export_nerfstudio");
  const std::string out = dir / "ns";
  const auto r = c3reg_test::run_c3reg("export nerfstudio " + gt + " --fov 110 --size 201x161 --points 3000 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(out + "/transforms.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["camera_model"] == "OPENCV");
  CHECK((j["w"] == 201 && j["h"] == 161));
  const double fx = j["fl_x"], fy = j["fl_y"], cx = j["cx"], cy = j["cy"];
  CHECK(cx == 100.5);
  CHECK(j["k1"] == 0.0);
  const double depth_unit_m = j["depth_unit_scale_factor"];
  CHECK(depth_unit_m == Approx(100.0 / 65535 / 1000).epsilon(1e-12));

  const std::vector<Eigen::Isometry3d> poses = c3reg::gt::read_c3vd_pose_file(gt + "/pose.txt");
  REQUIRE(j["frames"].size() == poses.size());
  std::vector<Eigen::Matrix4d> c2w(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& f = j["frames"][i];
    CHECK(f["file_path"] == "images/" + c3reg::export_frame_name(static_cast<int>(i)));
    CHECK(fs::exists(out + "/" + f["file_path"].get<std::string>()));
    CHECK(fs::exists(out + "/" + f["depth_file_path"].get<std::string>()));
    CHECK(fs::exists(out + "/" + f["mask_path"].get<std::string>()));
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) c2w[i](a, b) = f["transform_matrix"][a][b];
    // Back to c3reg: flip the camera's y and z, metres to mm.
    Eigen::Matrix4d back = c2w[i];
    back.col(1) *= -1;
    back.col(2) *= -1;
    back.block<3, 1>(0, 3) *= 1000;
    CHECK((back - poses[i].matrix()).cwiseAbs().maxCoeff() < 1e-9);
  }

  // sparse_pc.ply's points, through nerfstudio's camera (looking along -z, y up): the raw depth image's code times
  // depth_unit_scale_factor is the point's distance along the view axis, in metres.
  std::ifstream ply(out + "/sparse_pc.ply");
  std::string line;
  long count = -1;
  while (std::getline(ply, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) count = std::stol(line.substr(15));
  CHECK(count > 500);
  std::vector<cv::Mat> codes;
  for (std::size_t i = 0; i < poses.size(); ++i)
    codes.push_back(cv::imread(out + "/" + j["frames"][i]["depth_file_path"].get<std::string>(), cv::IMREAD_UNCHANGED));
  long read = 0, placed = 0;
  double worst_m = 0;
  for (double x, y, z; ply >> x >> y >> z;) {
    int R, G, B;
    ply >> R >> G >> B;
    ++read;
    // The frame that sees it at the depth it says: at least one of them.
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector4d X = c2w[i].inverse() * Eigen::Vector4d(x, y, z, 1);
      if (!(X.z() < 0)) continue;
      const double px = fx * X.x() / -X.z() + cx, py = -fy * X.y() / -X.z() + cy;
      const int u = static_cast<int>(std::lround(px - 0.5)), v = static_cast<int>(std::lround(py - 0.5));
      if (u < 0 || v < 0 || u >= 201 || v >= 161) continue;
      const double d = codes[i].at<uint16_t>(v, u) * depth_unit_m;
      if (std::abs(px - 0.5 - u) + std::abs(py - 0.5 - v) < 1e-6 && d > 0) {
        worst_m = std::max(worst_m, std::abs(d + X.z()));
        ++placed;
        break;
      }
    }
  }
  CHECK(read == count);
  CHECK(placed == count);  // every point sits on a pixel centre of the frame that sampled it
  CHECK(worst_m < 2e-6);
}

TEST_CASE("c3reg export: bad input is refused, naming what is wrong, and nothing is written", "[export][bad_input]") {
  const std::string gt = rendered_gt(3);
  c3reg_test::TempDir dir("export_bad");
  const std::string out = dir / "out";
  auto r = c3reg_test::run_c3reg("export colmap " + (dir / "nothing") + " --fov 100 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "nothing/rendergt.yaml") && Contains("expected a `c3reg rendergt` output folder"));
  r = c3reg_test::run_c3reg("export colmap " + gt + " --fov 180 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--fov 180"));
  r = c3reg_test::run_c3reg("export nerfstudio " + gt + " --fov 100 --size 64 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--size '64'"));
  r = c3reg_test::run_c3reg("export tiff " + gt + " --out " + out);
  CHECK(r.exit_code == 2);

  // A render that did not finish, and one whose sequence has fewer frames than its pose.txt.
  const std::string partial = dir / "partial";
  fs::copy(gt, partial);
  {
    std::ifstream in(partial + "/rendergt.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("status: complete"), 16, "status: incomplete");
    c3reg_test::write_file(partial + "/rendergt.yaml", s);
  }
  r = c3reg_test::run_c3reg("export colmap " + partial + " --fov 100 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(partial + "/rendergt.yaml: status is 'incomplete'"));
  r = c3reg_test::run_c3reg("export colmap " + gt + " --fov 100 --size 64x48 --out " + out +
                            " --set sequence.num_frames=2");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(gt + "/pose.txt: holds 3 frames") && Contains("has 2"));
  // A missing depth frame.
  fs::remove(partial + "/0001_depth.tiff");
  fs::copy_file(gt + "/rendergt.yaml", partial + "/rendergt.yaml", fs::copy_options::overwrite_existing);
  r = c3reg_test::run_c3reg("export colmap " + partial + " --fov 100 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(partial + "/0001_depth.tiff: no such file"));
  CHECK_FALSE(fs::exists(out));

  // A depth frame of the wrong size, found while the frames are written: the staged folder goes with the error.
  const std::string wrong = dir / "wrong";
  fs::copy(gt, wrong);
  cv::imwrite(wrong + "/0002_depth.tiff", cv::Mat(10, 12, CV_16U, cv::Scalar(100)));
  r = c3reg_test::run_c3reg("export nerfstudio " + wrong + " --fov 100 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(wrong + "/0002_depth.tiff"));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    INFO(entry.path());
    CHECK((entry.path() == fs::path(partial) || entry.path() == fs::path(wrong)));
  }
  // A config whose camera is not the one the ground truth was rendered with.
  r = c3reg_test::run_c3reg("export colmap " + gt + " --fov 100 --size 64x48 --out " + out + " --set camera.a0=200");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(gt + "/rendergt.yaml: the ground truth was rendered with camera.a0 = ") &&
                           Contains("--config"));
  CHECK_FALSE(fs::exists(out));

  // An existing folder is kept without --overwrite.
  fs::create_directories(out);
  c3reg_test::write_file(out + "/keep.txt", "x");
  r = c3reg_test::run_c3reg("export colmap " + gt + " --fov 100 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(out + ": already exists"));
  CHECK(fs::exists(out + "/keep.txt"));
}
