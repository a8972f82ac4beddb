// `c3reg report`: the page of a tiny real registration and of a tiny rendergt folder holds the result's numbers
// and verdict, every stage and images that decode to their sizes; it is balanced HTML; a folder of neither kind and
// an existing report are refused without writing. Plus the HTML pieces and colour previews on their own.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "c3reg/report/gt_previews.h"
#include "c3reg/report/html.h"
#include "c3reg/report/result_csv.h"
#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using c3reg::report::html_escape;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every element the page opens is closed, in order; void elements (<meta>, <img>, <br>) have no end tag. Returns
// "" or what is wrong. The page's text is escaped, so '<' only ever starts a tag.
std::string unbalanced_tags(const std::string& html) {
  static const std::set<std::string> kVoid = {"meta", "img", "br", "hr", "link", "input"};
  std::vector<std::string> open;
  for (std::size_t i = html.find('<'); i != std::string::npos; i = html.find('<', i + 1)) {
    if (html.compare(i, 2, "<!") == 0) continue;  // <!DOCTYPE html>
    const bool closing = html[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1), k = j;
    while (k < html.size() && std::isalnum(static_cast<unsigned char>(html[k]))) ++k;
    const std::string tag = html.substr(j, k - j);
    if (tag.empty()) return "a '<' at byte " + std::to_string(i) + " starts no tag";
    if (html.find('>', k) == std::string::npos) return "<" + tag + " never ends";
    if (!closing) {
      if (!kVoid.count(tag)) open.push_back(tag);
    } else if (open.empty() || open.back() != tag) {
      return "</" + tag + "> at byte " + std::to_string(i) + " closes " + (open.empty() ? "nothing" : open.back());
    } else {
      open.pop_back();
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> is never closed";
}

struct EmbeddedImage {
  int width_attr = 0, height_attr = 0;
  cv::Mat image;
};

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t a = tag.find(key);
  if (a == std::string::npos) return "";
  const std::size_t b = tag.find('"', a + key.size());
  return tag.substr(a + key.size(), b - a - key.size());
}

// Every <img> of the page by its alt text, decoded from its data URI.
std::map<std::string, EmbeddedImage> embedded_images(const std::string& html) {
  std::map<std::string, EmbeddedImage> images;
  for (std::size_t i = html.find("<img "); i != std::string::npos; i = html.find("<img ", i + 1)) {
    const std::string tag = html.substr(i, html.find('>', i) - i);
    const std::string src = attribute(tag, "src"), prefix = "data:image/png;base64,";
    INFO(tag.substr(0, 200));
    REQUIRE(src.compare(0, prefix.size(), prefix) == 0);
    const std::string png = c3reg::report::base64_decode(src.substr(prefix.size()));
    EmbeddedImage e;
    e.image = cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
    REQUIRE(!e.image.empty());
    e.width_attr = std::stoi(attribute(tag, "width"));
    e.height_attr = std::stoi(attribute(tag, "height"));
    const std::string alt = attribute(tag, "alt");
    REQUIRE(images.count(alt) == 0);
    images[alt] = e;
  }
  return images;
}

cv::Size file_size(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  REQUIRE(!m.empty());
  return m.size();
}

}  // namespace

TEST_CASE("report: base64 and HTML escaping round-trip and refuse malformed input", "[report]") {
  // RFC 4648's test vectors.
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
      {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    CHECK(c3reg::report::base64_encode(plain) == coded);
    CHECK(c3reg::report::base64_decode(coded) == plain);
  }
  std::string all_bytes;
  for (int b = 0; b < 256; ++b) all_bytes += static_cast<char>(b);
  CHECK(c3reg::report::base64_decode(c3reg::report::base64_encode(all_bytes)) == all_bytes);
  CHECK_THAT(c3reg_test::error_of([] { c3reg::report::base64_decode("Zm9"); }), Contains("not a multiple of 4"));
  CHECK_THAT(c3reg_test::error_of([] { c3reg::report::base64_decode("Zm=v"); }), Contains("is not base64"));
  CHECK_THAT(c3reg_test::error_of([] { c3reg::report::base64_decode("Zm9*"); }), Contains("character 3 ('*')"));

  CHECK(html_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  c3reg::report::HtmlWriter w;
  w.open("p");
  w.text("<script>");
  CHECK_THAT(c3reg_test::error_of([&] { w.close("div"); }), Contains("closing <div> while <p> is open"));
  CHECK_THAT(c3reg_test::error_of([&] { w.finish(); }), Contains("<p> was never closed"));
  w.close("p");
  CHECK(w.finish() == "<p>&lt;script&gt;</p>\n");
}

TEST_CASE("report: colour previews mark missing values black and map known values to known colours", "[report]") {
  cv::Mat depth(2, 2, CV_32FC1, cv::Scalar(0));
  depth.at<float>(0, 1) = 50;
  depth.at<float>(1, 0) = 100;
  depth.at<float>(1, 1) = std::nanf("");
  CHECK(c3reg::report::depth_preview_range_mm(depth) == 100);
  const cv::Mat d = c3reg::report::depth_preview(depth, 100);
  CHECK(d.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 0));  // no surface
  CHECK(d.at<cv::Vec3b>(1, 1) == cv::Vec3b(0, 0, 0));
  CHECK(d.at<cv::Vec3b>(1, 0)[1] > d.at<cv::Vec3b>(0, 1)[1]);  // viridis: deeper is lighter (more green)
  CHECK(c3reg::report::depth_scale_bar(100, 338).size() == cv::Size(338, 80));

  cv::Mat normals(1, 2, CV_32FC3, cv::Scalar(1, -1, 0));
  cv::Mat surface = (cv::Mat_<uint8_t>(1, 2) << 255, 0);
  const cv::Mat n = c3reg::report::normals_preview(normals, surface);
  CHECK(n.at<cv::Vec3b>(0, 0) == cv::Vec3b(128, 0, 255));  // B = z 0 -> 128, G = y -1 -> 0, R = x +1 -> 255
  CHECK(n.at<cv::Vec3b>(0, 1) == cv::Vec3b(0, 0, 0));

  cv::Mat flow(1, 4, CV_32FC2);
  flow.at<cv::Vec2f>(0, 0) = {10, 0};  // full scale to the right: hue 0, red
  flow.at<cv::Vec2f>(0, 1) = {0, 0};   // no motion: white
  flow.at<cv::Vec2f>(0, 2) = {std::nanf(""), std::nanf("")};
  flow.at<cv::Vec2f>(0, 3) = {-3, 4};  // |f| = 5
  CHECK(c3reg::report::flow_preview_range_px(flow) == 10);
  const cv::Mat f = c3reg::report::flow_preview(flow, 10);
  CHECK(f.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 255));
  CHECK(f.at<cv::Vec3b>(0, 1) == cv::Vec3b(255, 255, 255));
  CHECK(f.at<cv::Vec3b>(0, 2) == cv::Vec3b(0, 0, 0));
  CHECK(c3reg::report::flow_wheel(10, 240).size() == cv::Size(240, 240));

  cv::Mat shading(1, 2, CV_8UC1, cv::Scalar(200)), occluding = (cv::Mat_<uint8_t>(1, 2) << 255, 0);
  const cv::Mat o = c3reg::report::occlusion_preview(shading, occluding);
  CHECK(o.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 255));
  CHECK(o.at<cv::Vec3b>(0, 1) == cv::Vec3b(120, 120, 120));
}

TEST_CASE("report: a registration's page holds its transform, verdict, stages and images of the right sizes",
          "[report][end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("report_reg");
  const std::string dir = out / "r";
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + dir +
                                   " --set keyframes.K=2 --set 'registration.scales=[0.125, 0.25]'"
                                   " --set 'optimizer={plugin: cmaes, population: 8, max_generations: 3}'");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  const auto r = c3reg_test::run_c3reg("report " + dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("wrote " + dir + "/report.html"));
  const std::string html = read_text(dir + "/report.html");
  CHECK(unbalanced_tags(html) == "");

  const YAML::Node result = YAML::LoadFile(dir + "/result.yaml");
  for (const auto& v : result["final_transform"]["matrix_row_major"])
    CHECK_THAT(html, Contains("<td class=\"num\">" + v.Scalar() + "</td>"));
  CHECK_THAT(html, Contains("<span class=\"status-" + result["verdict"]["status"].Scalar() + "\">"));
  for (const auto& finding : result["verdict"]["findings"])
    CHECK_THAT(html, Contains(html_escape(finding["text"].Scalar())));
  REQUIRE(result["stages"].size() == 2);
  for (std::size_t s = 0; s < result["stages"].size(); ++s) {
    const YAML::Node st = result["stages"][s];
    const std::string scale = c3reg::number_text(st["scale"].as<double>(), 4);
    const std::string size = st["image_px"][0].Scalar() + " x " + st["image_px"][1].Scalar();
    CHECK_THAT(html, Contains("<tr><td>" + std::to_string(s + 1) + "</td><td>" + scale + "</td><td>" + size +
                              "</td><td>cmaes</td><td>" + st["evaluations"].Scalar() + "</td><td>" +
                              st["generations"].Scalar() + "</td><td>" + st["stop_reason"].Scalar()));
  }
  CHECK_THAT(html, Contains("roll about the mean viewing axis"));
  CHECK_THAT(html, Contains(c3reg::number_text(result["uncertainty"]["vertex_sigma_mm"].as<double>(), 4)));
  for (const char* missing : {"No generations.csv", "has no uncertainty", "No overlays", "No frame_scores.csv"})
    CHECK_THAT(html, !Contains(missing));  // nothing of a full result is missing
  // Two stages of 3 generations leave the curvature indefinite (seed 7): its infinite sigmas read as inf.
  if (!result["uncertainty"]["positive_definite"].as<bool>())
    CHECK_THAT(html, Contains("these sigmas do not describe a minimum"));

  // One convergence plot, the per-frame plot and both overlays of each keyframe, decoding to their sizes; the
  // overlays are shown magnified 4 times.
  const auto images = embedded_images(html);
  CHECK(images.size() == 2 + 2 * result["keyframes"].size());
  REQUIRE(images.count("convergence"));
  CHECK(images.at("convergence").image.size() == cv::Size(960, 480));
  REQUIRE(images.count("frame scores"));
  CHECK(images.at("frame scores").image.size() == file_size(dir + "/frame_scores.png"));
  for (const auto& k : result["keyframes"])
    for (const char* which : {"initial", "final"}) {
      char name[64];
      std::snprintf(name, sizeof name, "keyframe_%04d_%s.png", k.as<int>(), which);
      INFO(name);
      REQUIRE(images.count(std::string("overlay ") + name));
      const EmbeddedImage& e = images.at(std::string("overlay ") + name);
      const cv::Size size = file_size(dir + "/overlays/" + name);
      CHECK(e.image.size() == size);
      CHECK(e.width_attr == 4 * size.width);
      CHECK(e.height_attr == 4 * size.height);
    }
  for (const auto& [alt, e] : images)
    if (alt.rfind("overlay ", 0) != 0) CHECK(e.width_attr == e.image.cols);

  // The convergence chart starts each stage's line where the previous stage's evaluations end.
  const auto rows = c3reg::report::read_generations_csv(dir + "/generations.csv");
  CHECK(rows.size() == 6);  // 2 stages x 3 generations
  CHECK(rows.back().stage == 2);
}

TEST_CASE("report: a rendergt folder's page previews the first, middle and last frame with legends",
          "[report][end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("report_gt");
  const std::string dir = out / "gt";
  auto gt = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --transform " + seq + "/gt.yaml --quiet --out " +
                                  dir + " --set sequence.num_frames=5");
  INFO(gt.output);
  REQUIRE(gt.exit_code == 0);
  const auto r = c3reg_test::run_c3reg("report " + dir + " --out " + out / "page.html");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(dir + "/report.html"));
  const std::string html = read_text(out / "page.html");
  CHECK(unbalanced_tags(html) == "");
  CHECK_THAT(html, Contains("rendergt ground truth"));
  CHECK_THAT(html, Contains("frame 0 has no flow"));
  const auto images = embedded_images(html);
  const cv::Size camera = file_size(dir + "/0000_depth.tiff");
  // Frames 0, 2 and 4: depth, normals and occlusion each, flow for 2 and 4; then the two legends.
  CHECK(images.size() == 3 * 3 + 2 + 2);
  for (int f : {0, 2, 4})
    for (const char* kind : {"depth", "normals", "occlusion", "flow"}) {
      const std::string alt = std::string(kind) + " of frame " + std::to_string(f);
      INFO(alt);
      if (f == 0 && std::string(kind) == "flow") {
        CHECK(images.count(alt) == 0);
        continue;
      }
      REQUIRE(images.count(alt));
      CHECK(images.at(alt).image.size() == camera);
    }
  REQUIRE(images.count("depth scale bar"));
  CHECK(images.at("depth scale bar").image.size() == cv::Size(338, 80));
  REQUIRE(images.count("flow colour wheel"));
  CHECK(images.at("flow colour wheel").image.size() == cv::Size(240, 240));
  // Where the depth file has no surface, its preview is black.
  const cv::Mat depth = cv::imread(dir + "/0002_depth.tiff", cv::IMREAD_UNCHANGED);
  const cv::Mat preview = images.at("depth of frame 2").image;
  int checked = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      if (depth.at<uint16_t>(v, u) == 0) {
        CHECK(preview.at<cv::Vec3b>(v, u) == cv::Vec3b(0, 0, 0));
        ++checked;
      }
  CHECK(checked > 0);  // the scope's mask leaves corners without surface
}

TEST_CASE("report: a folder of neither kind is refused naming it, and an existing report is not overwritten",
          "[report]") {
  c3reg_test::TempDir out("report_refuse");
  fs::create_directories(out / "empty");
  auto r = c3reg_test::run_c3reg("report " + out / "empty");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("c3reg: error: report: " + out / "empty" +
                                " is neither a registration result folder (no result.yaml) nor a rendergt folder"));
  CHECK(fs::is_empty(out / "empty"));
  r = c3reg_test::run_c3reg("report " + out / "missing");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(out / "missing" + " is not a folder"));

  const std::string kVerdict =
      "verdict:\n  status: check\n  findings:\n    - kind: budget\n      text: \"<stopped> & 'early'\"\n";
  // A result with only its transforms and a verdict: the missing pieces are notes, not errors.
  const std::string dir = out / "bare";
  fs::create_directories(dir);
  c3reg_test::write_file(dir + "/result.yaml",
                         std::string("final_transform:\n  params: [0.1, 0.2, 0.3, 1, 2, 3]\n") +
                             "initial_transform:\n  params: [0.1, 0.2, 0.3, 1, 2, 4]\n" +
                             kVerdict);
  // matrix_row_major is what the page shows; a result without one is malformed for the report.
  r = c3reg_test::run_c3reg("report " + dir);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir + "/result.yaml: 'final_transform.matrix_row_major' is not a list of 16 numbers"));
  CHECK_FALSE(fs::exists(dir + "/report.html"));
  c3reg_test::write_file(dir + "/result.yaml",
                         "final_transform:\n  matrix_row_major: [1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1]\n"
                         "initial_transform:\n  matrix_row_major: [1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 4, 0, 0, 0, 1]\n" +
                             kVerdict);
  r = c3reg_test::run_c3reg("report " + dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string html = read_text(dir + "/report.html");
  CHECK(unbalanced_tags(html) == "");
  CHECK_THAT(html, Contains("&lt;stopped&gt; &amp; &#39;early&#39;"));
  CHECK_THAT(html, Contains("No generations.csv in the folder"));
  CHECK_THAT(html, Contains("result.yaml has no uncertainty"));
  CHECK_THAT(html, Contains("No frame_scores.csv in the folder"));
  // T_initial^-1 T_final moves 1 mm along -z and does not turn.
  CHECK_THAT(html,
             Contains("<td>translation of T_initial^-1 T_final (depends on the mesh&#39;s origin)</td><td>1</td>"));
  CHECK(embedded_images(html).empty());

  // The report exists: a second run refuses and leaves it as it was; --overwrite replaces it.
  c3reg_test::write_file(dir + "/report.html", "earlier");
  r = c3reg_test::run_c3reg("report " + dir);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("exists; pass --overwrite to replace it"));
  CHECK(read_text(dir + "/report.html") == "earlier");
  r = c3reg_test::run_c3reg("report " + dir + " --overwrite");
  CHECK(r.exit_code == 0);
  CHECK(read_text(dir + "/report.html") == html);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(dir))
    CHECK((e.path().filename() == "result.yaml" || e.path().filename() == "report.html"));
}

TEST_CASE("report: frame_scores.csv with an infinite loss (a frame that rendered no edges) is read, not refused",
          "[report]") {
  c3reg_test::TempDir out("report_inf");
  const std::string path = out / "frame_scores.csv";
  const std::string header = std::string(c3reg::kFrameScoresHeader) + "\n";
  c3reg_test::write_file(path, header + "0,0.5,1,0,0,0,0,0,0,0,0\n1,inf,0,1,0,0,0,2,0,0,0.5\n2,nan,0,1,0,0,0,0,0,-2,0.25\n");
  const c3reg::FrameScores s = c3reg::report::read_frame_scores_csv(path);
  REQUIRE(s.loss.size() == 3);
  CHECK(s.loss[0] == 0.5);
  CHECK(std::isinf(s.loss[1]));
  CHECK(std::isnan(s.loss[2]));
  CHECK(s.suspect[1]);
  CHECK(s.own_minimum[1].shift[3] == 2);
  CHECK(s.own_minimum[2].shift[5] == -2);
  CHECK(s.own_minimum[1].drop == 0.5);
  // A result written before the per-frame probes is read too, without them.
  c3reg_test::write_file(path, "frame,loss,is_keyframe,suspect\n0,0.5,1,0\n1,0.7,0,1\n");
  const c3reg::FrameScores old = c3reg::report::read_frame_scores_csv(path);
  CHECK(old.suspect == std::vector<bool>{false, true});
  CHECK(old.own_minimum.empty());
  c3reg_test::write_file(path, header + "0,zero,1,0,0,0,0,0,0,0,0\n");
  CHECK_THROWS_WITH(c3reg::report::read_frame_scores_csv(path), Contains(":2: value 2 of 11 ('zero') is not a number"));
}
