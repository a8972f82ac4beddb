// The authors' working folder (config.ini, model.obj, pose.txt, mask.png, rgb/, depth/): read in place by register
// and rendergt, converted by `c3reg import c3vd`, each broken config.ini refused with its line; and the in-place
// update of a config by sync and align.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "c3reg/error.h"
#include "c3reg/gt/pose_file.h"
#include "c3reg/plugin.h"
#include "c3reg/recording/c3vd_folder.h"
#include "c3reg/recording/sequence_config.h"
#include "c3reg/run_config.h"
#include "c3reg/transform.h"
#include "c3vd_fixture.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using c3reg_test::doubles;

std::string c3vd_folder_of_fixture(const std::string& root, const std::string& drop = "", const std::string& extra = "") {
  return c3reg_test::write_c3vd_folder(c3reg_test::small_sequence_dir(), root + "/SAMPLE_DIR", drop, extra);
}

c3reg::Registry& registry() { return c3reg_test::test_registry(); }

// The error message of loading the folder, or "" if it loads and resolves.
std::string load_error(const std::string& dir) {
  try {
    c3reg::resolve_run_config(c3reg::load_sequence_config(dir, {}), registry());
  } catch (const c3reg::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("c3vd folder: config.ini reads as the sequence it was written from", "[c3vd]") {
  c3reg_test::TempDir tmp("c3vd_read");
  const std::string dir = c3vd_folder_of_fixture(tmp.path());
  const std::string seq = c3reg_test::small_sequence_dir();
  const c3reg::RunConfig from_ini = c3reg::resolve_run_config(c3reg::load_sequence_config(dir, {}), registry());
  const c3reg::RunConfig from_yaml =
      c3reg::resolve_run_config(c3reg::Config::load(seq + "/config.yaml", {}), registry());
  const c3reg::SequenceSettings &a = from_ini.sequence, &b = from_yaml.sequence;
  CHECK(a.hand_eye.X.isApprox(b.hand_eye.X, 1e-12));
  CHECK(a.hand_eye.A_cal.isApprox(b.hand_eye.A_cal, 1e-12));
  CHECK(a.hand_eye.B_cal.isApprox(b.hand_eye.B_cal, 1e-12));
  CHECK(a.initial_transform.isApprox(b.initial_transform, 1e-15));
  CHECK(a.pose_start_time_s == b.pose_start_time_s);
  CHECK(a.rgb_path(3) == dir + "/rgb/0003.png");
  CHECK(a.mesh_path == dir + "/model.obj");
  CHECK(a.mask_path == dir + "/mask.png");
  CHECK(from_ini.camera.name == "omni");
  for (const char* k : {"cx", "cy", "a0", "a2", "a3", "a4", "c", "d", "e"})
    CHECK(from_ini.camera.params.get_double(k) == from_yaml.camera.params.get_double(k));
  CHECK(from_ini.camera.params.get_int("width_px") == from_yaml.camera.params.get_int("width_px"));
  // The config.ini path (or the folder) names the same sequence.
  CHECK(c3reg::load_sequence_config(dir + "/config.ini", {}).path() == dir + "/config.ini");
}

TEST_CASE("c3vd folder: modelTransform is R = Rz Ry Rx in radians, then mm", "[c3vd]") {
  // Rz(90°)·Rx(90°) sends x to y and y to z; the other order, Rx·Rz, would send x to z.
  const double h = 1.5707963267948966;
  c3reg_test::TempDir tmp("c3vd_euler");
  const std::string dir = c3vd_folder_of_fixture(tmp.path(), "modelTransform",
                                                 "modelTransform = " + c3reg::number_text(h, 17) + ", 0, " +
                                                     c3reg::number_text(h, 17) + ", 1, 2, 3\n");
  const c3reg::RunConfig run = c3reg::resolve_run_config(c3reg::load_sequence_config(dir, {}), registry());
  const Eigen::Isometry3d T = c3reg::transform_from_params(run.sequence.initial_transform);
  CHECK((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  CHECK((T.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  CHECK((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  CHECK(T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST_CASE("c3vd folder: each broken config.ini is refused naming the file and line", "[c3vd]") {
  struct Case {
    const char* drop;
    const char* extra;
    const char* message;
    int line;  // 0: no line (a missing key)
  };
  // The fixture writes 18 lines, the comment first, so an extra line is line 19 (one key dropped: line 18).
  const Case cases[] = {
      {"cx", "", "missing key cx (a C3VD config.ini needs width, height, cx", 0},
      {"", "popsize = 50\n", "unknown key 'popsize'; did you mean 'popSize'?", 19},
      {"modelTransform", "modelTransform = 0, 0, 0, 1, 2\n", "'modelTransform' needs 6 comma-separated values, found 5", 18},
      {"poseStartTime", "poseStartTime = soon\n", "'poseStartTime' ('soon') is not a number", 18},
      {"X", "X = 1,0,0,0, 0,1,0,0, 0,0,2,0, 0,0,0,1\n", "not orthonormal", 18},
      {"a1", "a1 = 0.5\n", "no a1 term", 18},
      {"", "width = 10\n", "'width' is given twice (also on line 2)", 19},
      {"", "deltaR\n", "expected 'key=value'", 19},
      {"", "Acal = 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1\n", "'Acal' and 'A_cal' are the same key", 19},
  };
  for (const Case& c : cases) {
    INFO(c.message);
    c3reg_test::TempDir tmp("c3vd_bad");
    const std::string dir = c3vd_folder_of_fixture(tmp.path(), c.drop, c.extra);
    const std::string where = dir + "/config.ini" + (c.line ? ":" + std::to_string(c.line) + ":" : ":");
    const std::string error = load_error(dir);
    CHECK_THAT(error, Contains(where) && Contains(c.message));
  }
}

TEST_CASE("c3vd folder: a value out of range names config.ini's line, not the YAML made from it", "[c3vd]") {
  c3reg_test::TempDir tmp("c3vd_range");
  const std::string dir = c3vd_folder_of_fixture(tmp.path(), "a0", "a0 = -5\n");
  CHECK_THAT(load_error(dir), Contains(dir + "/config.ini:18") && Contains("camera.a0"));
  // Frames of another size than config.ini's: the mask, then (with no mask) the frame, each naming the width's line.
  c3reg_test::TempDir tmp3("c3vd_size");
  const std::string dir3 = c3vd_folder_of_fixture(tmp3.path(), "width", "width = 300\n");
  const auto reg = c3reg_test::run_c3reg("register " + dir3 + " --quiet");
  CHECK(reg.exit_code == 1);
  CHECK_THAT(reg.output, Contains(dir3 + "/mask.png: mask is 338x270, expected 300x270 (the camera's width_px x "
                                         "height_px, " + dir3 + "/config.ini:18 (width))"));
  CHECK_FALSE(fs::exists(dir3 + "/results"));
  const auto reg2 = c3reg_test::run_c3reg("register " + dir3 + " --quiet --set 'sequence.mask=\"\"'");
  CHECK(reg2.exit_code == 1);
  CHECK_THAT(reg2.output, Contains("/rgb/00") && Contains(".png: frame is 338x270, expected 300x270") &&
                              Contains(dir3 + "/config.ini:18 (width)"));
  // sync and mask, which read the frames first, say the same of the frame.
  for (const char* command : {"sync ", "mask --out /dev/null/never.png "}) {
    INFO(command);
    const auto r = c3reg_test::run_c3reg(command + dir3);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(".png: frame is 338x270, expected 300x270") && Contains(dir3 + "/config.ini:18 (width)"));
  }
  // A missing model.obj is named.
  c3reg_test::TempDir tmp2("c3vd_nomesh");
  const std::string dir2 = c3vd_folder_of_fixture(tmp2.path());
  fs::remove(dir2 + "/model.obj");
  CHECK_THAT(load_error(dir2), Contains(dir2 + "/model.obj: missing"));
  // A folder that is not a C3VD folder.
  CHECK_THAT(load_error(tmp.path()), Contains("a folder without config.ini"));
}

TEST_CASE("c3vd folder: register and rendergt run on it directly, in results/ and render/", "[c3vd]") {
  c3reg_test::TempDir tmp("c3vd_run");
  const std::string dir = c3vd_folder_of_fixture(tmp.path());
  const auto reg = c3reg_test::run_c3reg("register " + dir +
                                         " --quiet --write-transform --set keyframes.K=2 --set registration.scales=[0.25]"
                                         " --set optimizer.population=12 --set optimizer.max_generations=8");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  REQUIRE(fs::exists(dir + "/results/result.yaml"));
  // --write-transform put the result into config.ini's modelTransform, leaving the other lines as they were.
  const YAML::Node result = YAML::LoadFile(dir + "/results/result.yaml");
  const std::vector<double> final_params = doubles(result["final_transform"]["params"]);
  const auto ini = c3reg::read_c3vd_ini(dir + "/config.ini");
  REQUIRE(ini.at("modelTransform").values.size() == 6);
  for (int i = 0; i < 6; ++i) CHECK(std::stod(ini.at("modelTransform").values[i]) == Approx(final_params[i]).epsilon(1e-12));
  CHECK(ini.at("modelTransform").line == 17);
  CHECK_THAT(read_text(dir + "/config.ini"), Contains("; C3VD working folder made from"));

  const auto gt = c3reg_test::run_c3reg("rendergt " + dir + " --quiet");
  INFO(gt.output);
  REQUIRE(gt.exit_code == 0);
  CHECK(fs::exists(dir + "/render/0000_depth.tiff"));
  CHECK(fs::exists(dir + "/render/pose.txt"));
  CHECK_THAT(read_text(dir + "/render/rendergt.yaml"), Contains("config.ini (sequence.initial_transform)"));
}

TEST_CASE("c3vd import: writes the equivalent YAML, paths relative to where it goes", "[c3vd]") {
  c3reg_test::TempDir tmp("c3vd_import");
  const std::string dir = c3vd_folder_of_fixture(tmp.path());
  const std::string out = tmp / "elsewhere/seq.yaml";
  fs::create_directories(tmp / "elsewhere");
  const auto r = c3reg_test::run_c3reg("import c3vd " + dir + " --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const c3reg::RunConfig imported = c3reg::resolve_run_config(c3reg::Config::load(out, {}), registry());
  const c3reg::RunConfig in_place = c3reg::resolve_run_config(c3reg::load_sequence_config(dir, {}), registry());
  CHECK(fs::equivalent(imported.sequence.mesh_path, in_place.sequence.mesh_path));
  CHECK(fs::equivalent(imported.sequence.rgb_path(0), in_place.sequence.rgb_path(0)));
  CHECK(imported.sequence.hand_eye.X.isApprox(in_place.sequence.hand_eye.X, 0));
  CHECK(imported.sequence.initial_transform == in_place.sequence.initial_transform);
  // An existing file is kept.
  const auto again = c3reg_test::run_c3reg("import c3vd " + dir + " --out " + out);
  CHECK(again.exit_code == 1);
  CHECK_THAT(again.output, Contains(out + ": exists; pass --overwrite"));
}

TEST_CASE("sequence config update: the value changes in place, every other line stays", "[c3vd]") {
  c3reg_test::TempDir tmp("config_update");
  const std::string path = tmp / "config.yaml";
  const std::string before =
      "# my recording\n"
      "sequence:\n"
      "  mesh: model.obj   # the phantom\n"
      "  pose_start_time_s: 0.25   # from sync\n"
      "  initial_transform:\n"
      "    - 0\n"
      "    - 0\n"
      "    - 0\n"
      "    - 0\n"
      "    - 0\n"
      "    - 0\n"
      "\n"
      "  # hand-eye\n"
      "  X: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
      "loss: edge_product  # the paper's\n";
  c3reg_test::write_file(path, before);
  c3reg::update_sequence_config(c3reg::Config::load(path, {}), c3reg::SequenceValue::PoseStartTime, {1.125});
  c3reg::update_sequence_config(c3reg::Config::load(path, {}), c3reg::SequenceValue::InitialTransform,
                                {0.5, -0.25, 0, 1, 2, 3.5});
  CHECK(read_text(path) ==
        "# my recording\n"
        "sequence:\n"
        "  mesh: model.obj   # the phantom\n"
        "  pose_start_time_s: 1.125   # from sync\n"
        "  initial_transform: [0.5, -0.25, 0, 1, 2, 3.5]\n"
        "\n"
        "  # hand-eye\n"
        "  X: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
        "loss: edge_product  # the paper's\n");
  // Once more on the flow list, then a key that is not there yet.
  c3reg::update_sequence_config(c3reg::Config::load(path, {}), c3reg::SequenceValue::InitialTransform, {0, 0, 0, 0, 0, 7});
  CHECK_THAT(read_text(path), Contains("  initial_transform: [0, 0, 0, 0, 0, 7]\n\n  # hand-eye"));
  const std::string bare = tmp / "bare.yaml";
  c3reg_test::write_file(bare, "sequence:\n  mesh: m.obj\nloss: edge_l1\n");
  c3reg::update_sequence_config(c3reg::Config::load(bare, {}), c3reg::SequenceValue::PoseStartTime, {2});
  CHECK(read_text(bare) == "sequence:\n  mesh: m.obj\n  pose_start_time_s: 2\nloss: edge_l1\n");
  const std::string none = tmp / "none.yaml";
  c3reg_test::write_file(none, "loss: edge_l1\n");
  c3reg::update_sequence_config(c3reg::Config::load(none, {}), c3reg::SequenceValue::PoseStartTime, {-0.5});
  CHECK(read_text(none) == "loss: edge_l1\nsequence:\n  pose_start_time_s: -0.5\n");
  // A flow-style sequence is not rewritten; the file is left as it was.
  const std::string flow = tmp / "flow.yaml";
  c3reg_test::write_file(flow, "sequence: {mesh: m.obj}\n");
  CHECK_THROWS_WITH(c3reg::update_sequence_config(c3reg::Config::load(flow, {}), c3reg::SequenceValue::PoseStartTime, {1}),
                    Contains(flow + ": cannot write sequence.pose_start_time_s = 1"));
  CHECK(read_text(flow) == "sequence: {mesh: m.obj}\n");
}

namespace {

// C3VDv3's working folder as its deformation/utils/config.ini lays it out: world input mode, so no A_cal, B_cal,
// X or modelTransform; the mask and material named; a1 written 0.0, with the tabs and trailing blanks that file
// has; the fixture's own intrinsics (C3VDv3's later ones have c = 1, d = e = 0; the fixture's do not, and the
// renders are compared with the fixture's). pose_txt is its pose log.
std::string write_c3vdv3_folder(const std::string& dir, const std::string& pose_txt) {
  // The v1 folder's files, then C3VDv3's pose log and config.ini in place of v1's.
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::write_c3vd_folder(seq, dir);
  c3reg_test::write_file(dir + "/pose.txt", pose_txt);
  const YAML::Node cfg = YAML::LoadFile(seq + "/config.yaml");
  const YAML::Node cam = cfg["camera"];
  std::ostringstream ini;
  ini << "; omnidirectional camera intrinsics\nwidth = " << cam["width_px"].Scalar() << "\nheight = "
      << cam["height_px"].Scalar() << "\ncx = " << cam["cx"].Scalar() << "\ncy = " << cam["cy"].Scalar()
      << "\na0 = " << cam["a0"].Scalar() << " \t\t\t\na1 = 0.0\na2 = " << cam["a2"].Scalar() << "\na3 = "
      << cam["a3"].Scalar() << "\na4 = " << cam["a4"].Scalar() << "\nc = " << cam["c"].Scalar() << "\nd = "
      << cam["d"].Scalar() << "\ne = " << cam["e"].Scalar() << "\n\n"
      << "; poses/mesh are already in the same world frame\nworldInputMode = 1\n\n"
      << "; freeze OBJ vertices/normals\ndisableMeshUpdates = 0\n\n; corner mask\nmask = mask.png\n\n"
      << "; start time in pose log\nposeStartTime = 0\n\n; material\nmaterialFile = model.mtl\n";
  c3reg_test::write_file(dir + "/config.ini", ini.str());
  return dir;
}

}  // namespace

TEST_CASE("c3vd folder: C3VDv3's config.ini in world input mode renders the cameras its pose.txt gives", "[c3vd]") {
  // The v1 folder of the small fixture, rendered at the truth, gives each frame's camera in the mesh's frame
  // (render/pose.txt, 16 values a line, column-major): exactly what a C3VDv3 world-input pose.txt holds. The v3
  // folder made from it, read unmodified, must render the same cameras, hence the same depth.
  c3reg_test::TempDir tmp("c3vdv3");
  const std::string v1 = c3vd_folder_of_fixture(tmp.path());
  const std::string gt = c3reg_test::small_sequence_dir() + "/gt.yaml";
  const auto r1 = c3reg_test::run_c3reg("rendergt " + v1 + " --quiet --transform " + gt + " --set sequence.num_frames=6");
  INFO(r1.output);
  REQUIRE(r1.exit_code == 0);
  const std::string v3 = write_c3vdv3_folder(tmp / "V3_DIR", read_text(v1 + "/render/pose.txt"));

  const c3reg::RunConfig run = c3reg::resolve_run_config(c3reg::load_sequence_config(v3, {}), registry());
  CHECK(run.sequence.hand_eye.X.isApprox(Eigen::Isometry3d::Identity(), 0));
  CHECK(run.sequence.hand_eye.A_cal.isApprox(Eigen::Isometry3d::Identity(), 0));
  CHECK(run.sequence.initial_transform == c3reg::TransformParams::Zero());
  CHECK(run.sequence.frame_rate_hz == 29.97);  // C3VDv3's built-in rate
  CHECK(fs::equivalent(run.sequence.mask_path, v3 + "/mask.png"));

  const auto r3 = c3reg_test::run_c3reg("rendergt " + v3 + " --quiet --set sequence.num_frames=6");
  INFO(r3.output);
  REQUIRE(r3.exit_code == 0);
  const auto poses1 = c3reg::gt::read_c3vd_pose_file(v1 + "/render/pose.txt");
  const auto poses3 = c3reg::gt::read_c3vd_pose_file(v3 + "/render/pose.txt");
  REQUIRE(poses3.size() == 6);
  for (std::size_t f = 0; f < 6; ++f) CHECK(poses3[f].isApprox(poses1[f], 1e-12));
  for (const char* f : {"0000_depth.tiff", "0005_depth.tiff"}) {
    INFO(f);
    const cv::Mat d1 = cv::imread(v1 + "/render/" + f, cv::IMREAD_UNCHANGED);
    const cv::Mat d3 = cv::imread(v3 + "/render/" + f, cv::IMREAD_UNCHANGED);
    REQUIRE(d1.size() == d3.size());
    cv::Mat diff;
    cv::absdiff(d1, d3, diff);
    CHECK(cv::countNonZero(d1) > static_cast<int>(d1.total() / 2));
    CHECK(cv::countNonZero(diff > 1) == 0);  // at most one count (1/655 mm) apart anywhere
  }

  // The v3-only keys checked where they are: a switch that is not 0 or 1, a deforming mesh that c3reg cannot render
  // yet, and the keys world input mode does not drop.
  c3reg_test::TempDir bad("c3vdv3_bad");
  const std::string pose = read_text(v1 + "/render/pose.txt");
  {
    const std::string d = write_c3vdv3_folder(bad / "a", pose);
    std::string ini = read_text(d + "/config.ini");
    ini.replace(ini.find("worldInputMode = 1"), 18, "worldInputMode = 2");
    c3reg_test::write_file(d + "/config.ini", ini);
    CHECK_THAT(load_error(d), Contains("config.ini:16") && Contains("'worldInputMode' must be 0 or 1, found 2"));
  }
  {
    const std::string d = write_c3vdv3_folder(bad / "b", pose);
    c3reg_test::write_file(d + "/vertex_positions.bin", std::string(12, '\0'));
    CHECK_THAT(load_error(d), Contains("config.ini:19") && Contains("deforming mesh") &&
                                  Contains("set disableMeshUpdates = 1"));
    std::string ini = read_text(d + "/config.ini");
    ini.replace(ini.find("disableMeshUpdates = 0"), 22, "disableMeshUpdates = 1");
    c3reg_test::write_file(d + "/config.ini", ini);
    CHECK(load_error(d).empty());
  }
  {
    const std::string d = write_c3vdv3_folder(bad / "c", pose);
    std::string ini = read_text(d + "/config.ini");
    ini.replace(ini.find("worldInputMode = 1"), 18, "worldInputMode = 0");
    c3reg_test::write_file(d + "/config.ini", ini);
    CHECK_THAT(load_error(d), Contains("missing keys A_cal, B_cal, X, modelTransform"));
  }
}
