// The c3reg program as a user meets it: help, version, exit codes, and bad input refused in one clear line with
// no partial output left behind.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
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
  CHECK(c3reg_test::run_c3reg("-V").output == version.output);
  // The exit codes are documented where a user looks first.
  CHECK_THAT(help.output, Contains("Exit codes: 0 success; 1 bad input or a failed run"));
  CHECK_THAT(help.output, Contains("2 usage error"));
}

TEST_CASE("usage errors are one c3reg: error: line with a did-you-mean, and exit code 2") {
  auto r = c3reg_test::run_c3reg("regster");
  CHECK(r.exit_code == 2);
  CHECK(r.output ==
        "c3reg: error: unknown command 'regster'; did you mean 'register'?; see 'c3reg --help' for its commands\n");
  r = c3reg_test::run_c3reg("synth phantm --out x.obj");
  CHECK(r.exit_code == 2);
  CHECK(r.output == "c3reg: error: unknown command 'synth phantm'; did you mean 'synth phantom'?; see 'c3reg synth "
                    "--help' for its commands\n");
  r = c3reg_test::run_c3reg("register --bogus x");
  CHECK(r.exit_code == 2);
  CHECK(r.output == "c3reg: error: unknown option '--bogus' for 'c3reg register'; see 'c3reg register --help'\n");
  r = c3reg_test::run_c3reg("register config.yaml --overwite");
  CHECK(r.exit_code == 2);
  CHECK(r.output == "c3reg: error: unknown option '--overwite' for 'c3reg register'; did you mean '--overwrite'?; "
                    "see 'c3reg register --help'\n");
  r = c3reg_test::run_c3reg("-x");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("c3reg: error: unknown option '-x' for 'c3reg'"));
  r = c3reg_test::run_c3reg("register");
  CHECK(r.exit_code == 2);
  CHECK(r.output == "c3reg: error: c3reg register: config is required; see 'c3reg register --help'\n");
  r = c3reg_test::run_c3reg("");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("c3reg: error: 'c3reg' needs a command: register, rendergt, evaluate"));
  // A malformed value is a usage error too, and a negative number is a value, not an unknown option.
  r = c3reg_test::run_c3reg("synth phantom --out x.obj --length -5");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("c3reg: error: c3reg synth phantom: --length: Value -5 not in range"));
}

namespace {
// The subcommand paths of `c3reg PATH --help`'s "Subcommands:" list, recursively ("synth phantom", ...).
std::vector<std::string> subcommands(const std::string& path) {
  std::vector<std::string> out;
  const std::string help = c3reg_test::run_c3reg(path + " --help").output;
  const std::size_t at = help.find("Subcommands:\n");
  if (at == std::string::npos) return out;
  std::istringstream lines(help.substr(at + 13));
  std::string line;
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    if (line.size() < 3 || line[2] == ' ') continue;  // a description's second line (CLI11 indents it)
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    const std::string sub = path.empty() ? name : path + " " + name;
    out.push_back(sub);
    for (const auto& deeper : subcommands(sub)) out.push_back(deeper);
  }
  return out;
}

// The help text of `flag` in `help` ("" when the command has no such flag): what follows the flag and its type
// after a gap of two or more spaces, or the next line when CLI11 put it there.
std::string flag_help(const std::string& help, const std::string& flag) {
  std::istringstream lines(help);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t at = line.find("  " + flag);
    if (at == std::string::npos || line.find_first_not_of(' ') != at + 2) continue;
    const std::size_t end = at + 2 + flag.size();
    if (end < line.size() && line[end] != ' ') continue;  // --seed, not --seeds
    const std::size_t gap = line.find("  ", end);
    if (gap != std::string::npos && line.find_first_not_of(' ', gap) != std::string::npos)
      return line.substr(line.find_first_not_of(' ', gap));
    std::getline(lines, line);
    return line.substr(line.find_first_not_of(' '));
  }
  return "";
}
}  // namespace

TEST_CASE("a shared flag has the same help text on every command that takes it") {
  const std::vector<std::string> commands = subcommands("");
  REQUIRE(std::find(commands.begin(), commands.end(), "synth phantom") != commands.end());
  REQUIRE(commands.size() > 15);
  std::map<std::string, std::map<std::string, std::vector<std::string>>> texts;  // flag -> text -> commands
  for (const auto& cmd : commands) {
    const std::string help = c3reg_test::run_c3reg(cmd + " --help").output;
    for (const char* flag : {"--seed", "--threads", "--quiet", "--plugin-path", "--overwrite", "--dry-run", "--json"}) {
      const std::string text = flag_help(help, flag);
      if (!text.empty()) texts[flag][text].push_back(cmd);
    }
  }
  for (const auto& [flag, by_text] : texts) {
    INFO(flag);
    for (const auto& [text, cmds] : by_text) INFO("'" << text << "' on " << cmds.size() << " commands, e.g. " << cmds[0]);
    CHECK(by_text.size() == 1);
  }
  // Where the issue asked for them.
  auto has = [&](const std::string& flag, const std::string& cmd) {
    for (const auto& [text, cmds] : texts[flag])
      if (std::find(cmds.begin(), cmds.end(), cmd) != cmds.end()) return true;
    return false;
  };
  for (const char* cmd : {"register", "rendergt", "sweep"}) CHECK(has("--dry-run", cmd));
  for (const char* cmd : {"evaluate", "sync", "bench keyframe"}) CHECK(has("--json", cmd));
  for (const char* cmd : {"synth phantom", "synth sequence", "register", "rendergt", "landscape", "undistort",
                          "export colmap", "export nerfstudio"})
    CHECK(has("--overwrite", cmd));
  for (const char* cmd : {"synth phantom", "synth sequence", "register"}) CHECK(has("--seed", cmd));
  for (const char* cmd : {"register", "rendergt", "landscape", "undistort", "export colmap", "export nerfstudio"})
    CHECK(has("--threads", cmd));
  for (const char* cmd : {"register", "rendergt", "sync", "plugins", "sweep", "bench keyframe"})
    CHECK(has("--plugin-path", cmd));
}

TEST_CASE("synth phantom refuses to replace an existing file without --overwrite") {
  c3reg_test::TempDir dir("phantom");
  const std::string out = dir / "p.obj";
  c3reg_test::write_file(out, "mine\n");
  auto r = c3reg_test::run_c3reg("synth phantom --out " + out + " --length 40");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(out) && Contains("--overwrite"));
  std::ifstream in(out);
  CHECK(std::string((std::istreambuf_iterator<char>(in)), {}) == "mine\n");
  r = c3reg_test::run_c3reg("synth phantom --out " + out + " --length 40 --overwrite");
  CHECK(r.exit_code == 0);
  CHECK(fs::file_size(out) > 1000);
}

TEST_CASE("a dry run (--dry-run) prints the resolved config and the plan, and writes nothing") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("dry");
  auto r = c3reg_test::run_c3reg("register " + seq + "/config.yaml --dry-run --seed 3 --out " + dir / "reg");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("# resolved config"));
  CHECK_THAT(r.output, Contains("seed: 3"));  // --seed N is --set seed=N
  CHECK_THAT(r.output, Contains("dry run: would register " + seq + "/config.yaml into " + dir / "reg"));
  CHECK_THAT(r.output, Contains("  stage 1: scale "));
  r = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --dry-run --threads 1 --out " + dir / "gt");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("threads: 1"));
  CHECK_THAT(r.output, Contains("dry run: would render 30 of 30 frames"));
  for (const auto& e : fs::directory_iterator(dir.path())) FAIL("written: " << e.path());
  // A dry run still refuses what the run would: a missing input, named.
  r = c3reg_test::run_c3reg("register " + seq + "/config.yaml --dry-run --set sequence.mesh=missing.obj --out " +
                            dir / "reg");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("missing.obj: not found"));
}

TEST_CASE("evaluate --json prints one JSON object with the text form's fields") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("json");
  // A result at the truth: the gt file's transform under the keys a result has.
  std::ifstream in(seq + "/gt.yaml");
  std::string gt((std::istreambuf_iterator<char>(in)), {});
  std::string result = gt;
  result.replace(result.find("ground_truth_transform"), 22, "final_transform");
  c3reg_test::write_file(dir / "result.yaml", result);
  auto text = c3reg_test::run_c3reg("evaluate " + dir / "result.yaml --gt " + seq + "/gt.yaml");
  INFO(text.output);
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.output, Contains("rotation_error_deg: 0.0000\ntranslation_error_mm: 0.0000\n"));
  auto json = c3reg_test::run_c3reg("evaluate " + dir / "result.yaml --gt " + seq + "/gt.yaml --json");
  INFO(json.output);
  REQUIRE(json.exit_code == 0);
  CHECK(json.output == "{\"rotation_error_deg\": 0.0000, \"translation_error_mm\": 0.0000}\n");
  c3reg_test::write_file(dir / "out.json", json.output);
  CHECK(c3reg_test::run_shell("python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); "
                              "assert d[\"rotation_error_deg\"] == 0' " + dir / "out.json").exit_code == 0);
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

TEST_CASE("bench keyframe times the renderer it is given, and refuses one that is not loaded") {
  c3reg_test::TempDir dir("bench-kf");
  const std::string mesh = dir / "p.obj";
  REQUIRE(c3reg_test::run_c3reg("synth phantom --out " + mesh + " --length 40 --seed 1").exit_code == 0);
  for (const char* renderer : {"embree", "raster"}) {
    INFO(renderer);
    auto r = c3reg_test::run_c3reg("bench keyframe --mesh " + mesh + " --scale 0.05 --repetitions 2 --json --renderer " +
                                   renderer);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("\"renderer\": \"" + std::string(renderer) + "\"") && Contains("\"keyframe_eval_ms\""));
  }
  // The name reaches the plugin registry: a bench that ignored it would time Embree and exit 0.
  auto r = c3reg_test::run_c3reg("bench keyframe --mesh " + mesh + " --scale 0.05 --repetitions 2 --renderer nosuch");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("nosuch"));
}
