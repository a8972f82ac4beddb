// Nothing that already existed is lost: AtomicFile and StagedDir, the output marker that `--overwrite` needs, the
// refusal of an output over a run's inputs, and the staging folders that a killed run leaves behind.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "c3reg/atomic_file.h"
#include "c3reg/output_folder.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The id of a process that has ended (and been reaped), for a staging folder "left by a killed run".
long dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A private copy of the small synthetic sequence, so a test that fails to protect it cannot spoil the shared one.
std::string copy_of_small_sequence(const c3reg_test::TempDir& dir) {
  const std::string seq = dir / "seq";
  fs::copy(c3reg_test::small_sequence_dir(), seq, fs::copy_options::recursive);
  return seq;
}

}  // namespace

TEST_CASE("AtomicFile: whole or nothing, under a short hidden name", "[output_safety]") {
  c3reg_test::TempDir dir("atomic");
  const std::string path = dir / "a.txt";
  {
    c3reg::AtomicFile f(path);
    f.write("first");
    CHECK_FALSE(fs::exists(path));  // not there until committed
    f.commit();
  }
  CHECK(read_text(path) == "first");
  {
    c3reg::AtomicFile f(path);
    f.write("second, never committed");
  }
  CHECK(read_text(path) == "first");
  CHECK(names_in(dir.path()) == std::vector<std::string>{"a.txt"});
  // A legal 250-character name stays legal: the temporary name does not grow with it.
  const std::string long_path = dir / std::string(250, 'x');
  c3reg::AtomicFile f(long_path);
  f.write("long");
  f.commit();
  CHECK(read_text(long_path) == "long");
}

TEST_CASE("StagedDir: refuses what it must not replace, replaces only its own folders", "[output_safety]") {
  c3reg_test::TempDir dir("staged");
  const std::string out = dir / "out";
  auto make = [&](const std::string& path, bool replace, const std::string& content) {
    c3reg::StagedDir s(path, replace);
    c3reg_test::write_file(s.path() + "/result.txt", content);
    s.commit();
  };
  make(out, false, "one");
  CHECK(read_text(out + "/result.txt") == "one");
  CHECK(c3reg::is_c3reg_output(out));

  SECTION("an existing folder is refused without replace, and replaced with it") {
    CHECK_THAT(c3reg_test::error_of([&] { make(out, false, "two"); }), Contains(out + ": already exists"));
    CHECK(read_text(out + "/result.txt") == "one");
    make(out, true, "two");
    CHECK(read_text(out + "/result.txt") == "two");
    CHECK(names_in(dir.path()) == std::vector<std::string>{"out"});  // no staging or retired folder left
  }
  SECTION("a folder c3reg did not write is never replaced") {
    const std::string mine = dir / "mine";
    fs::create_directories(mine);
    c3reg_test::write_file(mine + "/thesis.tex", "years of work");
    CHECK_THAT(c3reg_test::error_of([&] { make(mine, true, "x"); }),
               Contains(mine + ": is not a folder c3reg wrote") && Contains(".c3reg-output"));
    CHECK(read_text(mine + "/thesis.tex") == "years of work");
    // An empty folder holds nothing to lose.
    fs::create_directories(dir / "empty");
    make(dir / "empty", true, "x");
    CHECK(read_text(dir / "empty/result.txt") == "x");
  }
  SECTION("a file is never replaced by a folder") {
    c3reg_test::write_file(dir / "file", "data");
    CHECK_THAT(c3reg_test::error_of([&] { make(dir / "file", true, "x"); }), Contains("exists and is not a folder"));
    CHECK(read_text(dir / "file") == "data");
  }
  SECTION("a 250-character name is accepted") {
    const std::string long_out = dir / std::string(250, 'r');
    make(long_out, false, "long");
    CHECK(read_text(long_out + "/result.txt") == "long");
  }
  SECTION("an uncommitted folder leaves nothing behind") {
    {
      c3reg::StagedDir s(dir / "never", false);
      c3reg_test::write_file(s.path() + "/partial.txt", "x");
    }
    CHECK(names_in(dir.path()) == std::vector<std::string>{"out"});
  }
}

TEST_CASE("stale staging folders of ended processes are removed, and only those", "[output_safety]") {
  c3reg_test::TempDir dir("stale");
  const long dead = dead_pid();
  const std::string stale = dir / (".c3reg-stage-" + std::to_string(dead) + "-0");
  const std::string stale_file = dir / (".c3reg-tmp-" + std::to_string(dead) + "-3");
  const std::string unmarked = dir / (".c3reg-stage-" + std::to_string(dead) + "-1");  // same name, no marker
  const std::string alive = dir / (".c3reg-stage-" + std::to_string(getppid()) + "-0");  // a process that runs
  for (const auto& d : {stale, unmarked, alive}) fs::create_directories(d);
  c3reg::write_output_marker(stale);
  c3reg::write_output_marker(alive);
  c3reg_test::write_file(stale_file, "half a frame");
  c3reg_test::write_file(dir / ".c3reg-tmp-x", "not one of ours");

  c3reg::StagedDir s(dir / "new", false);  // cleans its parent
  CHECK_FALSE(fs::exists(stale));
  CHECK_FALSE(fs::exists(stale_file));
  CHECK(fs::exists(unmarked));
  CHECK(fs::exists(alive));
  CHECK(fs::exists(dir / ".c3reg-tmp-x"));
  CHECK(c3reg::is_c3reg_temp_name(".c3reg-stage-12-0"));
  CHECK_FALSE(c3reg::is_c3reg_temp_name(".c3reg-tmp-x"));
  CHECK_FALSE(c3reg::is_c3reg_temp_name("out.tmp-12-0"));
}

TEST_CASE("on a shared folder, another machine's temporaries are kept whatever their PID", "[output_safety]") {
  // A cluster's sweep folder: a PID of another node says nothing about a process here, so its staging is left.
  c3reg_test::TempDir dir("stale_hosts");
  char host[256] = {0};
  REQUIRE(gethostname(host, sizeof host - 1) == 0);
  const long dead = dead_pid();
  const std::string other = dir / (".c3reg-stage-" + std::to_string(dead) + "-0@another-node");
  const std::string other_file = dir / (".c3reg-tmp-" + std::to_string(dead) + "-1@another-node");
  const std::string here = dir / (".c3reg-stage-" + std::to_string(dead) + "-2@" + host);
  for (const auto& d : {other, here}) {
    fs::create_directories(d);
    c3reg::write_output_marker(d);
  }
  c3reg_test::write_file(other_file, "a frame another node is writing");
  CHECK(c3reg::is_c3reg_temp_name(".c3reg-stage-12-0@node7.cluster"));
  CHECK_FALSE(c3reg::is_c3reg_temp_name(".c3reg-stage-12-0@"));

  c3reg::StagedDir s(dir / "new", false);  // cleans its parent
  CHECK(fs::exists(other));
  CHECK(fs::exists(other_file));
  CHECK_FALSE(fs::exists(here));
  // The names this process makes carry its host.
  CHECK(c3reg::staging_dir_name(dir.path()).find(std::string("@") + host) != std::string::npos);
}

TEST_CASE("an output may not be or contain an input", "[output_safety]") {
  c3reg_test::TempDir dir("inputs");
  fs::create_directories(dir / "seq/rgb");
  c3reg_test::write_file(dir / "seq/config.yaml", "x");
  fs::create_directories(dir / "rgb2");
  fs::create_symlink(dir / "seq", dir / "link");
  const std::vector<std::string> inputs = {dir / "seq/config.yaml", dir / "seq/rgb"};
  auto error = [&](const std::string& out) {
    return c3reg_test::error_of([&] { c3reg::refuse_output_over_inputs(out, inputs); });
  };
  CHECK_THAT(error(dir / "seq"), Contains("--out contains an input of this run") && Contains("config.yaml"));
  CHECK_THAT(error(dir / "seq/rgb/"), Contains("--out is an input of this run"));
  CHECK_THAT(error(dir.path()), Contains("contains an input"));
  CHECK_THAT(error(dir / "link"), Contains("contains an input"));  // through a symbolic link
  CHECK_THAT(error(dir / "seq/../seq"), Contains("contains an input"));
  CHECK(error(dir / "seq/registration").empty());  // beside the inputs is fine
  CHECK(error(dir / "rgb2").empty());
  CHECK(error(dir / "seq/rgb").find("rgb2") == std::string::npos);
}

TEST_CASE("register, rendergt and undistort never replace a sequence's inputs or someone else's folder",
          "[output_safety][cli]") {
  c3reg_test::TempDir dir("cli_inputs");
  const std::string seq = copy_of_small_sequence(dir);
  const std::vector<std::string> before = names_in(seq);
  const std::string pose_log = read_text(seq + "/pose.txt");
  const std::string config = seq + "/config.yaml";

  SECTION("an output that is, or holds, the sequence's inputs, even with --overwrite") {
    struct Case {
      std::string command, out, expected;
    };
    const std::vector<Case> cases = {
        {"register " + config + " --quiet", seq, seq + ": --out contains an input of this run"},
        {"register " + config + " --quiet", seq + "/rgb", "--out is an input of this run"},
        {"rendergt " + config + " --quiet", seq, seq + ": --out contains an input of this run"},
        {"undistort " + config + " --fov 90 --size 64x48", seq, "--out contains an input of this run"}};
    for (const auto& c : cases) {
      const auto r = c3reg_test::run_c3reg(c.command + " --out " + c.out + " --overwrite");
      INFO(c.command << " --out " << c.out);
      CHECK(r.exit_code == 1);
      CHECK_THAT(r.output, Contains(c.expected));
    }
  }
  SECTION("a file, or a folder c3reg did not write, is never replaced, by register nor by rendergt") {
    c3reg_test::write_file(dir / "notes.txt", "keep");
    fs::create_directories(dir / "mine");
    c3reg_test::write_file(dir / "mine/data.csv", "keep");
    for (const char* command : {"register ", "rendergt "})
      for (const auto& [out, expected] : {std::make_pair(dir / "notes.txt", "notes.txt: exists and is not a folder"),
                                          std::make_pair(dir / "mine", "mine: is not a folder c3reg wrote")}) {
        const auto r = c3reg_test::run_c3reg(command + config + " --quiet --out " + out + " --overwrite");
        INFO(command << out);
        CHECK(r.exit_code == 1);
        CHECK_THAT(r.output, Contains(expected));
      }
    CHECK(read_text(dir / "notes.txt") == "keep");
    CHECK(read_text(dir / "mine/data.csv") == "keep");
  }
  CHECK(names_in(seq) == before);
  CHECK(read_text(seq + "/pose.txt") == pose_log);
}

TEST_CASE("output files: never an input, never a folder, replaced only with --overwrite", "[output_safety][cli]") {
  c3reg_test::TempDir dir("cli_files");
  const auto pairs = dir / "pairs.txt";
  REQUIRE(c3reg_test::run_c3reg("calibrate synth-pairs --count 8 --out " + pairs).exit_code == 0);
  const std::string original = read_text(pairs);
  auto r = c3reg_test::run_c3reg("calibrate handeye " + pairs + " --no-per-pair --overwrite --out " + pairs);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--out is an input of this run"));
  CHECK(read_text(pairs) == original);
  fs::create_directories(dir / "folder");
  r = c3reg_test::run_c3reg("calibrate handeye " + pairs + " --no-per-pair --overwrite --out " + (dir / "folder"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("folder: is a folder"));
}

TEST_CASE("a killed registration's staging folder is removed by the next run, SIGINT says what it removed",
          "[output_safety][cli]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("killed");
  const std::string long_run = std::string(C3REG_BINARY_DIR) + "/bin/c3reg register " + seq + "/config.yaml --quiet " +
                               "--set optimizer.1.max_generations=100000 --set optimizer.1.tol_sigma=1e-12 --out ";
  // Starts a long registration, waits until its staging folder exists, then sends SIGNAL; returns its stderr and
  // exit status.
  auto interrupt = [&](const std::string& out, int signal_number) {
    const std::string err = dir / "stderr.txt";
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", ("exec " + long_run + out + " > /dev/null 2> " + err).c_str(), (char*)nullptr);
      _exit(127);
    }
    // Its own staging folder (the name holds its PID), not one an earlier, killed run left.
    const std::string own = ".c3reg-stage-" + std::to_string(pid) + "-";
    bool staging = false;
    for (int i = 0; i < 600 && !staging; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (const auto& name : names_in(dir.path())) staging |= name.rfind(own, 0) == 0;
    }
    REQUIRE(staging);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, signal_number);
    int status = 0;
    waitpid(pid, &status, 0);
    return std::make_pair(read_text(err), status);
  };

  const auto [killed_err, killed_status] = interrupt(dir / "first", SIGKILL);
  CHECK(WIFSIGNALED(killed_status));
  int left = 0;
  for (const auto& name : names_in(dir.path())) left += name.rfind(".c3reg-stage-", 0) == 0;
  CHECK(left == 1);  // SIGKILL cannot be caught: the next run must clean up

  const auto [err, status] = interrupt(dir / "second", SIGINT);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGINT);
  CHECK_THAT(err, Contains("c3reg: interrupted by SIGINT; removed the partial " + (dir / "second")));
  CHECK(names_in(dir.path()) == std::vector<std::string>{"stderr.txt"});  // the killed run's folder went too
}

TEST_CASE("rendergt refuses to resume after an input file changed, naming it", "[output_safety][rendergt]") {
  c3reg_test::TempDir dir("resume_changed");
  const std::string seq = c3reg_test::small_sequence_dir();
  fs::copy_file(c3reg_test::fixture_phantom_path(), dir / "mesh.obj");
  const std::string render = "rendergt " + seq + "/config.yaml --quiet --transform " + seq + "/gt.yaml --out " +
                             (dir / "gt") + " --set sequence.num_frames=2 --set sequence.mesh=" + (dir / "mesh.obj");
  auto r = c3reg_test::run_c3reg(render);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  fs::remove(dir / "gt/0001_depth.tiff");  // as if interrupted
  std::ofstream(dir / "mesh.obj", std::ios::app) << "# edited, e.g. a face removed\n";  // same size class, new bytes
  r = c3reg_test::run_c3reg(render);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("rendered with other settings ('inputs.mesh' differs)"));
  CHECK_FALSE(fs::exists(dir / "gt/0001_depth.tiff"));  // nothing rendered from the new mesh
}
