// The binary against faults and hostile input, as a user meets them: a run killed midway, a case
// that hangs, output that cannot be written, shards that do not fit, a grader killed by its job
// runner, submissions with hostile names and text. Each test reproduces a defect found before the
// fix (results lost, a write outside --out, a child left spinning, a batch aborted).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

const std::string kSrc = SHADECHECK_SOURCE_DIR;

// The binary started in the background with its output in `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    setenv("LP_NUM_THREADS", "2", 1);
    std::vector<char*> argv{const_cast<char*>(SHADECHECK_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SHADECHECK_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// Result lines in a journal (results.jsonl) that parse
std::size_t journal_results(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("id") && j.contains("verdict")) ++n;
  }
  return n;
}

bool wait_for(const std::function<bool()>& cond, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return cond();
}

int exit_code_of(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string s;
  std::getline(stat, s);
  const auto close = s.rfind(')');
  return !s.empty() && close != std::string::npos && s.size() > close + 2 && s[close + 2] != 'Z';
}

// The children of `pid`, from /proc
std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string s;
    std::getline(stat, s);
    const auto close = s.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(s.substr(close + 2));
    char state;
    pid_t ppid;
    rest >> state >> ppid;
    if (ppid == pid) out.push_back(std::stoi(name));
  }
  return out;
}

TEST(Faults, KillNineMidRunLeavesTheFinishedResultsReadable) {
  TempDir dir;
  const std::string out = dir.str() + "/out", log = dir.str() + "/log";
  const pid_t pid = spawn({"run", kSrc + "/cases", "--out", out, "--no-images", "--no-history"}, log);
  ASSERT_TRUE(wait_for([&] { return journal_results(out + "/results.jsonl") >= 20; }, 120)) << read(log);
  kill(pid, SIGKILL);
  EXPECT_EQ(exit_code_of(pid), -SIGKILL);
  const std::size_t done = journal_results(out + "/results.jsonl");
  EXPECT_GE(done, 20u);
  EXPECT_FALSE(fs::exists(out + "/results.json"));  // the run did not end; its journal holds what it finished
  // Each finished line was printed as it finished, and the journal reads as a results file
  EXPECT_NE(read(log).find("PASS            "), std::string::npos);
  const Outcome rec = shadecheck("history --record '" + out + "/results.jsonl' --history '" + dir.str() + "/h.db'");
  ASSERT_EQ(rec.rc, 0) << rec.out;
  const Outcome h = shadecheck("history --history '" + dir.str() + "/h.db'");
  EXPECT_NE(h.out.find("1 run(s) shown"), std::string::npos) << h.out;
  // Every finished run is there to compare
  const Outcome d = shadecheck("diff '" + out + "/results.jsonl' '" + out + "/results.jsonl'");
  EXPECT_NE(d.out.find(", 0 added, " + std::to_string(done) + " unchanged"), std::string::npos) << d.out;
}

TEST(Faults, SigintKeepsWhatFinishedInResultsAndTheHistory) {
  TempDir dir;
  const std::string out = dir.str() + "/out", log = dir.str() + "/log", db = dir.str() + "/h.db";
  const pid_t pid = spawn({"run", kSrc + "/cases", "--out", out, "--no-images", "--history", db}, log);
  ASSERT_TRUE(wait_for([&] { return journal_results(out + "/results.jsonl") >= 10; }, 120)) << read(log);
  kill(pid, SIGINT);
  EXPECT_EQ(exit_code_of(pid), 2) << read(log);
  EXPECT_NE(read(log).find("INTERRUPTED     by Interrupt: stopped after "), std::string::npos) << read(log);
  const nlohmann::json j = nlohmann::json::parse(read(out + "/results.json"));
  EXPECT_GE(j["results"].size(), 10u);
  EXPECT_LT(j["results"].size(), j["planned_runs"].get<std::size_t>());
  EXPECT_TRUE(j.contains("interrupted"));
  const Outcome h = shadecheck("history --history '" + db + "'");
  EXPECT_NE(h.out.find("1 run(s) shown"), std::string::npos) << h.out;
  EXPECT_TRUE(children_of(pid).empty());
}


void write_cube_case(const TempDir& dir, const std::string& name, const std::string& frag = "cube.frag") {
  std::string t = shadecheck::testing::case_text("cube.vert");
  t.replace(t.find("width = 64\nheight = 64"), 22, "width = 256\nheight = 256");
  t.replace(t.find("t.cube"), 6, name);
  t.replace(t.find("\"cube.frag\""), 11, "\"" + frag + "\"");
  dir.write("cases/" + name + ".toml", t);
}

TEST(Faults, ALoopingCaseTimesOutAndTheOthersGetTheirVerdicts) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  dir.write("cases/loop.frag", shadecheck::testing::kLoopingFrag);
  write_cube_case(dir, "t.a_before");
  write_cube_case(dir, "t.b_loops", "loop.frag");
  write_cube_case(dir, "t.c_after");
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome r = shadecheck("run '" + dir.str() + "/cases' --target rgba8 --case-timeout 3 --no-history --out '" + dir.str() +
                               "/out'");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("PASS            t.a_before[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("TIMEOUT         t.b_loops[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no result within 3 s (--case-timeout)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS            t.c_after[rgba8]"), std::string::npos) << r.out;
  EXPECT_LT(seconds, 60.0);
  const nlohmann::json j = nlohmann::json::parse(read(dir.str() + "/out/results.json"));
  ASSERT_EQ(j["results"].size(), 3u);
  EXPECT_EQ(j["results"][1]["verdict"], "timeout");
}

TEST(Faults, AnImageThatCannotBeWrittenCostsItsImagesNotTheRun) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  write_cube_case(dir, "t.a");
  write_cube_case(dir, "t.b");
  dir.write("out/t.a", "a file where the images' folder should go\n");  // as a full disk would, refuses the write
  const Outcome s = shadecheck("run '" + dir.str() + "/cases' --target rgba8 --no-history --images all --out '" + dir.str() + "/out'");
  EXPECT_EQ(s.rc, 2) << s.out;
  EXPECT_NE(s.out.find("images not written: "), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("PASS            t.b[rgba8]"), std::string::npos) << s.out;
  const nlohmann::json j = nlohmann::json::parse(read(dir.str() + "/out/results.json"));
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_TRUE(j["results"][0].contains("write_error"));
  EXPECT_TRUE(fs::exists(dir.str() + "/out/t.b/rgba8/actual.png"));
}

TEST(Faults, AnUnwritableOutIsFoundBeforeAnythingRuns) {
  TempDir dir;
  dir.write("blocker", "x");
  const Outcome r = shadecheck("run '" + kSrc + "/cases/seed' --no-history --out '" + dir.str() + "/blocker/out'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("cannot make the folder " + dir.str() + "/blocker/out"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("PASS"), std::string::npos) << r.out;
}

TEST(HostileNames, ACaseNamedDotDotWritesNothingOutsideOut) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  std::string t = shadecheck::testing::case_text("cube.vert");
  t.replace(t.find("t.cube"), 6, "..");
  dir.write("cases/evil.toml", t);
  write_cube_case(dir, "t.good");
  const Outcome r = shadecheck("run '" + dir.str() + "/cases' --target rgba8 --no-history --out '" + dir.str() + "/top/out'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("evil.toml:2: bad case 'name'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS            t.good[rgba8]"), std::string::npos) << r.out;  // the rest still runs
  for (const auto& e : fs::directory_iterator(dir.str() + "/top")) EXPECT_EQ(e.path().filename(), "out");
}

TEST(HostileFiles, MergeRefusesMissingFieldsTheSameShardTwiceAndAMissingShard) {
  TempDir dir;
  const std::string a = dir.str() + "/a", b = dir.str() + "/b";
  ASSERT_EQ(shadecheck("run '" + kSrc + "/cases/seed' --shard 1/2 --no-images --no-history --out '" + a + "'").rc, 0);
  ASSERT_EQ(shadecheck("run '" + kSrc + "/cases/seed' --shard 2/2 --no-images --no-history --out '" + b + "'").rc, 0);
  const std::string m = "merge --out '" + dir.str() + "/m.json' ";
  EXPECT_EQ(shadecheck(m + "'" + a + "/results.json' '" + b + "/results.json'").rc, 0);
  Outcome r = shadecheck(m + "'" + a + "/results.json' '" + a + "/results.json'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("cannot be merged: shard 1/2 is also " + a + "/results.json: the same shard twice"), std::string::npos) << r.out;
  r = shadecheck(m + "'" + a + "/results.json'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("shard 2/2 is missing from the merge: give all 2 shards"), std::string::npos) << r.out;
  nlohmann::json broken = nlohmann::json::parse(read(b + "/results.json"));
  broken.erase("results");
  std::ofstream(dir.str() + "/broken.json") << broken.dump();
  r = shadecheck(m + "'" + a + "/results.json' '" + dir.str() + "/broken.json'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("broken.json: cannot be merged: no 'results' array"), std::string::npos) << r.out;
}

TEST(HostileFiles, ABaselineThatIsNoFileAndAHistoryRecordWithMarkupAreRefused) {
  TempDir dir;
  for (const std::string& b : {dir.str(), std::string("/dev/zero")}) {
    const Outcome r = shadecheck("run '" + kSrc + "/cases/seed' --no-images --no-history --baseline '" + b + "'");
    EXPECT_EQ(r.rc, 2) << b;
    EXPECT_NE(r.out.find(b + ": not a regular file"), std::string::npos) << r.out;
  }
  ASSERT_EQ(shadecheck("run '" + kSrc + "/cases/seed' --no-images --no-history --out '" + dir.str() + "/o'").rc, 0);
  nlohmann::json j = nlohmann::json::parse(read(dir.str() + "/o/results.json"));
  j["results"][0]["verdict"] = "<script>alert(1)</script>";
  std::ofstream(dir.str() + "/evil.json") << j.dump();
  const Outcome r = shadecheck("history --record '" + dir.str() + "/evil.json' --history '" + dir.str() + "/h.db'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("unknown verdict '<script>alert(1)</script>'"), std::string::npos) << r.out;
}

std::string assignment(const TempDir& dir, double timeout) {
  return dir.write("a.toml", "[assignment]\nprofile = \"webgl-guide\"\ncases_dir = \"" + kSrc + "/cases\"\ntimeout = " +
                                 std::to_string(timeout) + "\n[[case]]\nname = \"sphere.phong_point_per_fragment\"\npoints = 1\n");
}

TEST(GradingFaults, AGraderKilledByItsJobRunnerTakesItsChildWithIt) {
  // Before: after SIGTERM / SIGKILL / SIGINT to the grader, the child was adopted by init and kept spinning
  for (int sig : {SIGTERM, SIGKILL, SIGINT}) {
    TempDir dir;
    const std::string a = assignment(dir, 60);
    const pid_t pid = spawn({"grade", "--assignment", a, kSrc + "/tests/data/grading/submissions/broken_loops_forever", "--out",
                             dir.str() + "/g"},
                            dir.str() + "/log");
    std::vector<pid_t> kids;
    ASSERT_TRUE(wait_for([&] { return !(kids = children_of(pid)).empty(); }, 20)) << sig;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(pid, sig);
    exit_code_of(pid);
    for (pid_t k : kids) EXPECT_TRUE(wait_for([&] { return !alive(k); }, 5)) << "signal " << sig << ": child " << k << " survives";
  }
}

TEST(GradingFaults, SameNamesHostileNamesAndHostileTextEachKeepTheirOwnResult) {
  TempDir dir;
  const std::string good = read(kSrc + "/tests/data/grading/submissions/good_js/PointLightedSphere.js");
  // Two batches that each have a bob (once, the second overwrote the first), a file named
  // "...js" (once wrote into the parent of --out), a name that is not UTF-8 (once aborted the batch)
  dir.write("batch/bob/main.js", good);
  dir.write("batch2/bob/shadedCube.html", "<html><script>" + good + "</script></html>");
  dir.write("batch2/alice/shadedCube.html", "<html><script>" + good + "</script></html>");
  dir.write("loose/....js", good);
  dir.write("batch/caf\xe9/main.js", good);
  // NaN everywhere: the child's infinite max error once reached the parent as JSON null and
  // aborted the batch (type_error.302)
  const std::string ref = kSrc + "/tests/data/grading/submissions/good_reference/";
  std::string nan_frag = read(ref + "shader.frag");
  nan_frag.replace(nan_frag.find("gl_FragColor = vec4("), 20, "gl_FragColor = vec4(sqrt(u_Shininess - 1e9) + ");
  dir.write("batch/nan/shader.vert", read(ref + "shader.vert"));
  dir.write("batch/nan/shader.frag", nan_frag);
  // A student's #error with terminal escapes: once reached the grader's terminal raw
  dir.write("batch/eve/shader.vert", "void main() { gl_Position = vec4(0.0); }\n");
  dir.write("batch/eve/shader.frag", "#error \x1b[2J\x1b]0;owned\x07 caf\xe9\nvoid main() { gl_FragColor = vec4(1.0); }\n");
  const Outcome r = shadecheck("grade --assignment '" + assignment(dir, 5) + "' '" + dir.str() + "/batch' '" + dir.str() +
                               "/batch2' '" + dir.str() + "/loose/....js' --out '" + dir.str() + "/top/g' --no-images");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("Graded 7 submission(s)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "a raw ESC reached the terminal";
  EXPECT_NE(r.out.find("\\x1b[2J"), std::string::npos) << r.out;
  const std::string book = read(dir.str() + "/top/g/gradebook.csv");
  for (const char* name : {"\nbob,1,", "\nbob-2,1,", "\nalice,1,", "\n_..,1,", "\ncaf_,1,", "\neve,0,", "\nnan,0,1,graded"})
    EXPECT_NE(book.find(name), std::string::npos) << name << " in\n" << book;
  for (const auto& e : fs::directory_iterator(dir.str() + "/top")) EXPECT_EQ(e.path().filename(), "g");
  for (const char* sub : {"bob", "bob-2", "alice", "_..", "caf_", "eve", "nan"})
    EXPECT_TRUE(fs::exists(dir.str() + "/top/g/" + sub + "/results.json")) << sub;
  // A driver log that is not UTF-8 stays a compile error (it once turned into a crash of the child)
  EXPECT_NE(read(dir.str() + "/top/g/eve/results.json").find("compile-error: "), std::string::npos);
  // NaN is named as what it is, where it is, and what usually makes it
  EXPECT_NE(r.out.find("your shader outputs NaN at "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pow() of a negative number"), std::string::npos) << r.out;
}

}  // namespace
