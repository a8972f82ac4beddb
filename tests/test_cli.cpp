// The c3reg program as a user meets it: help, version, exit codes, and bad input refused in one clear line with
// no partial output left behind.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("help, version and usage errors behave as command-line users expect") {
  auto help = c3reg_test::run_c3reg("--help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("register"));
  auto sub = c3reg_test::run_c3reg("register --help");
  CHECK(sub.exit_code == 0);
  CHECK_THAT(sub.output, Contains("--set"));
  auto version = c3reg_test::run_c3reg("--version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.output, Contains("c3reg 0."));
  CHECK(c3reg_test::run_c3reg("no-such-command").exit_code != 0);
  CHECK(c3reg_test::run_c3reg("").exit_code != 0);
}

TEST_CASE("a missing config file is one line naming it, and a non-zero exit") {
  auto r = c3reg_test::run_c3reg("register /nonexistent/config.yaml");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("/nonexistent/config.yaml"));
}

namespace {
// A copy of the small sequence that a test may break; the result folder must not appear when it fails.
struct BrokenCopy {
  c3reg_test::TempDir dir{"broken"};
  std::string seq;
  BrokenCopy() {
    seq = dir / "seq";
    fs::copy(c3reg_test::small_sequence_dir(), seq, fs::copy_options::recursive);
  }
  c3reg_test::RunResult run(const std::string& extra = "") const {
    return c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + dir / "result " + extra);
  }
  bool result_left() const {
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (e.path().filename().string().rfind("result", 0) == 0) return true;
    return false;
  }
};
}  // namespace

TEST_CASE("a pose line with the wrong number of values names the file and line") {
  BrokenCopy b;
  std::ifstream in(b.seq + "/pose.txt");
  std::string text((std::istreambuf_iterator<char>(in)), {}), out;
  std::size_t second_line = text.find('\n') + 1;
  text.insert(text.find('\n', second_line), ",1.0");  // line 2 now has 18 values
  c3reg_test::write_file(b.seq + "/pose.txt", text);
  auto r = b.run();
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("pose.txt:2"));
  CHECK_FALSE(b.result_left());
}

TEST_CASE("a keyframe time outside the pose log is refused") {
  BrokenCopy b;
  auto r = b.run("--set sequence.pose_start_time_s=1000");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("pose.txt"));
  CHECK_FALSE(b.result_left());
}

TEST_CASE("frames of the wrong size and depth of the wrong bit depth are refused, naming the file") {
  {
    BrokenCopy b;
    cv::imwrite(b.seq + "/rgb/0005.png", cv::Mat(10, 12, CV_8UC3, cv::Scalar(1, 2, 3)));
    auto r = b.run("--set keyframes.K=3");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("rgb/0005.png"));
    CHECK_THAT(r.output, Contains("12x10"));
    CHECK_FALSE(b.result_left());
  }
  {
    BrokenCopy b;
    cv::Mat depth8 = cv::imread(b.seq + "/depth/0005.png", cv::IMREAD_UNCHANGED);
    depth8.convertTo(depth8, CV_8U, 1.0 / 257);
    cv::imwrite(b.seq + "/depth/0005.png", depth8);
    auto r = b.run("--set keyframes.K=3");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("depth/0005.png"));
    CHECK_THAT(r.output, Contains("16-bit"));
    CHECK_FALSE(b.result_left());
  }
}

TEST_CASE("a truncated or corrupt PNG frame, mask or depth file is one c3reg error with the byte, nothing from libpng") {
  // Keyframe 5 is the first of K = 3 in 30 frames. Cut short as an interrupted copy leaves it, or with one flipped
  // bit in its image data: libpng once printed "libpng error: ..." as the first line, naming no file.
  struct Case {
    const char* file;
    bool truncate;  // else one bit of the last IDAT is flipped
    const char* what;
  };
  for (const Case& c : {Case{"rgb/0005.png", true, "truncated"}, Case{"mask.png", false, "CRC-32"},
                        Case{"depth/0005.png", true, "truncated"}, Case{"rgb/0005.png", false, "CRC-32"}}) {
    INFO(c.file << (c.truncate ? " truncated" : " with a flipped bit"));
    BrokenCopy b;
    const std::string path = b.seq + "/" + c.file;
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    in.close();
    REQUIRE(bytes.size() > 200);
    if (c.truncate)
      bytes.resize(bytes.size() * 2 / 3);
    else
      bytes[bytes.rfind("IEND") - 40] ^= 0x04;  // inside the last IDAT's data, before its CRC
    c3reg_test::write_file(path, bytes);
    const auto r = b.run("--set keyframes.K=3");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.rfind("c3reg: error: " + path + ": byte ", 0) == 0);
    CHECK_THAT(r.output, Contains(c.what));
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_THAT(r.output, !Contains("libpng"));
    CHECK_FALSE(b.result_left());
  }
}

TEST_CASE("a malformed mesh is refused with its line, an unknown key with its suggestion") {
  BrokenCopy b;
  c3reg_test::write_file(b.dir / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  auto r = b.run("--set sequence.mesh=" + b.dir / "bad.obj");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("bad.obj:3"));
  auto k = b.run("--set optimizer.1.populaton=5");
  CHECK(k.exit_code == 1);
  CHECK_THAT(k.output, Contains("did you mean 'population'"));
  CHECK_FALSE(b.result_left());
}

TEST_CASE("an interrupted registration leaves no partial result folder") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("interrupted");
  // Runs long enough to be interrupted mid-optimization, then gets SIGTERM as a cluster scheduler would send it.
  const std::string cmd = "exec " + std::string(C3REG_BINARY_DIR) + "/bin/c3reg register " + seq +
                          "/config.yaml --quiet --out " + out / "result" +
                          " --set optimizer.1.max_generations=100000 --set optimizer.1.tol_sigma=1e-12 > /dev/null 2>&1";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Signal only once the run is staging its result (a hidden `.c3reg-stage-PID-N` folder beside --out), so the
  // test is of an interrupted run, not of one that had written nothing yet.
  auto staging = [&] {
    for (const auto& e : fs::directory_iterator(out.path()))
      if (e.path().filename().string().rfind(".c3reg-stage-", 0) == 0) return e.path().string();
    return std::string();
  };
  std::string staged;
  for (int waited_ms = 0; staged.empty() && waited_ms < 120000; waited_ms += 20) {
    usleep(20000);
    staged = staging();
    if (staged.empty() && waitpid(pid, nullptr, WNOHANG) == pid) FAIL("c3reg ended before staging its result");
  }
  if (staged.empty()) kill(pid, SIGKILL);
  INFO("staging folder: " << staged);
  REQUIRE_FALSE(staged.empty());
  CHECK(fs::is_directory(staged));
  CHECK(staged != out / "result");  // staged under another name, renamed only when complete
  REQUIRE(kill(pid, SIGTERM) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  // Ended by the signal, or by exiting with the shell's code for it (128 + SIGTERM).
  CHECK(((WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGTERM) ||
         (WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM)));
  for (const auto& e : fs::directory_iterator(out.path())) FAIL("left behind: " << e.path());
}
