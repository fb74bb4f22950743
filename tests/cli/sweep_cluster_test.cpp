// Sweeps beyond one process: `sweep --part K/N` + `merge`, and `mpirun -n N sweep`
// give the bytes of the single-process sweep; bad input, a killed rank and refused parts
// leave no output file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunCli;

const std::string kGrid =
    "sweep --model pmla --depth 5mm:30mm:5mm --decel 1:5:2 --set Kr=4000:6000:1000 --quiet";
const std::string kRandom =
    "sweep --model human --depth 5mm:30mm --decel 1:5 --set Kr=3000:8000 --random 90 --seed 7 "
    "--region lower-arm --quiet";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The single-process output of `args` (the reference every other way must match).
std::string Reference(const std::string& args, const fs::path& dir) {
  const fs::path ref = dir / "ref.csv";
  const CliResult r = RunCli(args + " --threads 1 --output " + ref.string());
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string text = Slurp(ref);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 50) << "too small a sweep to test";
  fs::remove(ref);
  return text;
}

TEST(SweepParts, MergedPartsAreTheWholeSweepByteForByte) {
  const fs::path dir = testing::TempDir("parts_merge");
  for (const std::string& args : {kGrid, kRandom}) {
    const std::string ref = Reference(args, dir);
    for (int k = 1; k <= 4; ++k) {
      const CliResult r = RunCli(args + " --threads 2 --chunk 5 --part " + std::to_string(k) +
                                 "/4 --output " + (dir / ("p" + std::to_string(k))).string());
      ASSERT_EQ(r.code, 0) << r.err;
    }
    // Given in any order.
    const std::string parts = (dir / "p3").string() + " " + (dir / "p1").string() + " " +
                              (dir / "p4").string() + " " + (dir / "p2").string();
    const CliResult m = RunCli("merge " + parts + " --output " + (dir / "all.csv").string());
    ASSERT_EQ(m.code, 0) << m.err;
    EXPECT_TRUE(Slurp(dir / "all.csv") == ref) << args;
    // A part is the sweep's header and its rows, after one part line.
    const std::string p1 = Slurp(dir / "p1");
    EXPECT_EQ(p1.rfind("# hrimpact sweep part 1/4: scenarios [0, ", 0), 0u) << p1.substr(0, 80);
  }
  fs::remove_all(dir);
}

// Each refusal: exit 2, one line naming the reason, no output file.
void ExpectRefused(const std::string& merge_args, const fs::path& out, const std::string& why) {
  const CliResult r = RunCli("merge " + merge_args + " --output " + out.string());
  EXPECT_EQ(r.code, 2) << merge_args << ": " << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << merge_args;
}

TEST(SweepParts, MergeRefusesOtherSweepsMissingRepeatedAndTruncatedParts) {
  const fs::path dir = testing::TempDir("parts_refuse");
  auto part = [&](const std::string& args, const std::string& kn, const std::string& name) {
    const CliResult r = RunCli(args + " --part " + kn + " --output " + (dir / name).string());
    EXPECT_EQ(r.code, 0) << r.err;
    return (dir / name).string();
  };
  const std::string a1 = part(kGrid, "1/3", "a1"), a2 = part(kGrid, "2/3", "a2"),
                    a3 = part(kGrid, "3/3", "a3");
  const std::string other = kGrid + " --set r=0.3";  // another sweep, same columns
  const std::string b2 = part(other, "2/3", "b2");
  // Monte Carlo parts of two seeds: the same columns, other rows.
  std::string seed8_args = kRandom;
  seed8_args.replace(seed8_args.find("--seed 7"), 8, "--seed 8");
  const std::string r1 = part(kRandom, "1/2", "r1"), r2 = part(seed8_args, "2/2", "r2");
  const fs::path out = dir / "merged.csv";
  ExpectRefused(a1 + " " + b2 + " " + a3, out, "different sweep");
  ExpectRefused(a1 + " " + a3, out, "part 2/3 is missing");
  ExpectRefused(a1 + " " + a2 + " " + a2 + " " + a3, out, "part 2/3 given twice");
  ExpectRefused(r1 + " " + r2, out, "different sweep");
  // A part cut short (its last row lost) is refused, as is a file that is no part.
  std::string cut = Slurp(a2);
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  testing::WriteText(dir / "cut", cut);
  ExpectRefused(a1 + " " + (dir / "cut").string() + " " + a3, out, "truncated");
  testing::WriteText(dir / "plain.csv", "index,model\n0,pmla\n");
  ExpectRefused((dir / "plain.csv").string(), out, "not a part file");
  // The whole merge still works from the same files.
  EXPECT_EQ(RunCli("merge " + a1 + " " + a2 + " " + a3 + " --output " + out.string()).code, 0);
  fs::remove_all(dir);
}

// merge checks what it copies: every row's fields, index and bytes (the part's
// checksum), and the paths it reads and writes.
TEST(SweepParts, MergeRefusesTamperedPartsAndUnsafePaths) {
  const fs::path dir = testing::TempDir("parts_content");
  std::vector<std::string> a;
  for (int k = 1; k <= 3; ++k) {
    a.push_back((dir / ("a" + std::to_string(k))).string());
    ASSERT_EQ(RunCli(kGrid + " --part " + std::to_string(k) + "/3 --output " + a.back()).code, 0);
  }
  const std::string a2 = Slurp(a[1]);
  std::vector<std::string> lines;
  for (std::size_t p = 0; p < a2.size(); p = a2.find('\n', p) + 1)
    lines.push_back(a2.substr(p, a2.find('\n', p) - p));
  ASSERT_GT(lines.size(), 6u);  // part line, header, rows, end line
  auto joined = [](const std::vector<std::string>& ls) {
    std::string t;
    for (const auto& l : ls) t += l + "\n";
    return t;
  };
  auto tampered = [&](const std::string& name, std::vector<std::string> ls) {
    testing::WriteText(dir / name, joined(ls));
    return a[0] + " " + (dir / name).string() + " " + a[2];
  };
  const fs::path out = dir / "merged.csv";
  auto rows = lines;
  rows[3] = "hello world";
  ExpectRefused(tampered("hello", rows), out, "hello:4:1: 1 field where the header has");
  rows = lines;
  rows[3].replace(rows[3].find(",pmla,"), 6, ",pmla\x01,");
  ExpectRefused(tampered("control", rows), out, "control:4:");
  rows = lines;
  const std::size_t digit = rows[3].find_last_of("123456789", rows[3].rfind(",ok"));
  rows[3][digit] = rows[3][digit] == '9' ? '8' : static_cast<char>(rows[3][digit] + 1);
  ExpectRefused(tampered("changed", rows), out, "checksum or end line does not match");
  rows = lines;
  std::swap(rows[2], rows[3]);
  ExpectRefused(tampered("swapped", rows), out, "swapped:3:1: index");
  rows = lines;
  rows[3] = rows[2];
  ExpectRefused(tampered("repeated", rows), out, "repeated:4:1: index");
  rows = lines;
  rows[4].insert(5, std::string(1, '\0'));
  ExpectRefused(tampered("nul", rows), out, "nul:5:6: NUL byte");
  // The output may not be a part, by name or through a link; the parts are kept.
  fs::create_hard_link(a[0], dir / "link");
  for (const std::string& target : {a[1], (dir / "link").string()}) {
    const CliResult r = RunCli("merge " + a[0] + " " + a[1] + " " + a[2] + " --output " + target);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("is also an input"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(Slurp(a[1]) == a2);
  // A FIFO as a part is refused by what it is, without waiting for a writer; a FIFO or a
  // device as the output too.
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const CliResult f = RunCli("merge " + a[0] + " " + (dir / "fifo").string() + " " + a[2] +
                             " --output " + out.string());
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_NE(f.err.find("fifo: is a FIFO, not a regular file"), std::string::npos) << f.err;
  for (const std::string target : {(dir / "fifo").string(), std::string("/dev/null")}) {
    const CliResult r = RunCli("merge " + a[0] + " " + a[1] + " " + a[2] + " --output " + target);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
}

// The same sweep in another number of parts is another split: the message shows the two
// fingerprints, which differ.
TEST(SweepParts, PartsOfAnotherSplitShowTwoFingerprints) {
  const fs::path dir = testing::TempDir("parts_split");
  const std::string p1 = (dir / "p1").string(), q2 = (dir / "q2").string();
  ASSERT_EQ(RunCli(kGrid + " --part 1/2 --output " + p1).code, 0);
  ASSERT_EQ(RunCli(kGrid + " --part 2/3 --output " + q2).code, 0);
  const CliResult r = RunCli("merge " + p1 + " " + q2 + " --output " + (dir / "m").string());
  EXPECT_EQ(r.code, 2);
  const std::size_t at = r.err.find("(fingerprint ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string mine = r.err.substr(at + 13, 16), theirs = r.err.substr(at + 35, 16);
  EXPECT_EQ(r.err.substr(at + 29, 6), ", not ") << r.err;
  EXPECT_NE(mine, theirs) << r.err;
  EXPECT_NE(r.err.find("split into 3 parts, not 2"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// An output name the file system cannot hold is refused before the sweep runs (no
// progress line), not when the finished file is renamed into place.
TEST(SweepParts, TooLongOutputNameIsRefusedBeforeTheSweep) {
  const fs::path dir = testing::TempDir("sweep_long_name");
  for (const std::string& target : {(dir / (std::string(300, 'n') + ".csv")).string(),
                                    (dir / "a").string() + std::string(5000, '/') + "b.csv"}) {
    const CliResult r = RunCli(
        "sweep --model pmla --depth 5mm:30mm:5mm --decel 1:5:2 --threads 1 --output " + target);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("bytes long"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("scenarios"), std::string::npos) << "the sweep ran: " << r.err;
  }
  EXPECT_EQ(Entries(dir), std::vector<std::string>{});
  fs::remove_all(dir);
}

TEST(SweepParts, BadPartFlagIsRefused) {
  for (const std::string& kn : {"0/3", "4/3", "3", "1/0", "a/b", "-1/3", "1/3x"}) {
    const CliResult r = RunCli(kGrid + " --part " + kn + " --output -");
    EXPECT_EQ(r.code, 2) << kn << ": " << r.err;
    EXPECT_NE(r.err.find("--part"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << kn;
  }
}

// The pid of the child of `parent` that is MPI rank `rank` (0 until it exists).
pid_t RankPid(pid_t parent, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string stat = Slurp(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::string env = Slurp(e.path() / "environ");
    for (std::size_t p = 0; p < env.size(); p = env.find('\0', p) + 1) {
      if (env.compare(p, want.size() + 1, want + '\0') == 0) return std::stoi(name);
      if (env.find('\0', p) == std::string::npos) break;
    }
  }
  return 0;
}

const std::string kLong =
    " sweep --model pmla --depth 5mm:30mm --decel 1:5 --random 100000000 --threads 1 --quiet";

// Runs `launch` + a long sweep into dir/out.csv, waits until its output is being
// written, sends `sig` to MPI rank `victim` (-1: to the process started), returns the
// exit status.
int KillMidway(const std::string& launch, const fs::path& dir, int victim, int sig) {
  const std::string cmd = "exec " + launch + HRIMPACT_CLI + kLong + " --output " +
                          (dir / "out.csv").string() + " >/dev/null 2>&1";
  const pid_t mpirun = ::fork();
  if (mpirun == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The output is open once the sweep runs.
  pid_t target = 0;
  for (int i = 0; i < 400 && target == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (!testing::SomeoneWritesIn(dir)) continue;
    target = victim < 0 ? mpirun : RankPid(mpirun, victim);
  }
  EXPECT_NE(target, 0) << "the sweep did not start";
  if (target != 0)
    ::kill(target, sig);
  else
    ::kill(mpirun, SIGKILL);
  int st = 0;
  ::waitpid(mpirun, &st, 0);
  return st;
}

// A sweep interrupted by SIGTERM or SIGINT leaves neither output nor temporary file;
// killed outright (SIGKILL: no handler runs) neither, as its output has no name yet.
TEST(SweepParts, ASignalMidwayLeavesNoFile) {
  const fs::path dir = testing::TempDir("sweep_signal");
  for (const int sig : {SIGTERM, SIGINT, SIGKILL}) {
    const int st = KillMidway("", dir, -1, sig);
    if (sig == SIGKILL) {
      EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << st;
    } else {
      // The tool's signal exit: temps removed, then exit 128 + signal (docs/robustness.md).
      EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 128 + sig) << st;
    }
    EXPECT_EQ(Entries(dir), std::vector<std::string>{}) << "signal " << sig;
  }
  fs::remove_all(dir);
}

#ifdef HRIMPACT_MPIEXEC

// mpirun with the variables that let it run as root set for this command only.
std::string Mpirun(const std::string& ranks_and_args) {
  return std::string("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
         HRIMPACT_MPIEXEC + " --oversubscribe " + ranks_and_args;
}

CliResult Sh(const std::string& cmd) {
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  const fs::path out = dir / ("mpi_out_" + tag), err = dir / ("mpi_err_" + tag);
  const int st = std::system((cmd + " >" + out.string() + " 2>" + err.string()).c_str());
  CliResult r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, Slurp(out), Slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}

TEST(SweepMpi, RanksAndThreadsGiveTheSingleProcessBytes) {
  const fs::path dir = testing::TempDir("mpi_same");
  struct Combo {
    int ranks, threads, chunk;
  };
  for (const auto& [args, combos] : {std::pair{kGrid, std::vector<Combo>{{2, 1, 7}, {3, 2, 1}}},
                                     std::pair{kRandom, std::vector<Combo>{{2, 2, 3}}}}) {
    const std::string ref = Reference(args, dir);
    for (const Combo c : combos) {
      const fs::path out = dir / "mpi.csv";
      const CliResult r = Sh(Mpirun("-n " + std::to_string(c.ranks) + " " + HRIMPACT_CLI + " " +
                                    args + " --threads " + std::to_string(c.threads) + " --chunk " +
                                    std::to_string(c.chunk) + " --output " + out.string()));
      ASSERT_EQ(r.code, 0) << r.err;
      EXPECT_TRUE(Slurp(out) == ref)
          << args << " on " << c.ranks << " ranks x " << c.threads << " threads, chunk " << c.chunk;
      EXPECT_EQ(Entries(dir), std::vector<std::string>{"mpi.csv"});
      fs::remove(out);
    }
  }
  // A part computed over MPI is the part computed alone.
  const fs::path alone = dir / "alone", spread = dir / "spread";
  ASSERT_EQ(RunCli(kGrid + " --part 2/3 --output " + alone.string()).code, 0);
  const CliResult r = Sh(Mpirun("-n 2 " + std::string(HRIMPACT_CLI) + " " + kGrid +
                                " --threads 1 --chunk 4 --part 2/3 --output " + spread.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Slurp(alone) == Slurp(spread));
  fs::remove_all(dir);
}

TEST(SweepMpi, BadInputOnAnyRankEndsEveryRankWithOneMessage) {
  const fs::path dir = testing::TempDir("mpi_bad");
  // The same command line on every rank; each rank reads p.toml in its own folder (as
  // nodes whose copies differ).
  for (const auto& [name, text] : {std::pair{"good", "model = \"pmla\"\nKr = 5000\n"},
                                   std::pair{"bad", "model = \"pmla\"\nKr = -5\n"},
                                   std::pair{"other", "model = \"pmla\"\nKr = 5100\n"}}) {
    fs::create_directories(dir / name);
    testing::WriteText(dir / name / "p.toml", text);
  }
  const fs::path out = dir / "out.csv";
  const std::string cli =
      std::string(HRIMPACT_CLI) + " " + kGrid + " --params p.toml --output " + out.string();
  auto in = [&](const char* folder) { return " -wdir " + (dir / folder).string() + " "; };
  const std::vector<std::string> files = {"bad", "good", "other"};
  // Rank 1 alone reads a bad file; then every rank.
  for (const std::string& ranks :
       {"-n 1" + in("good") + cli + " --threads 1 : -n 1" + in("bad") + cli + " --threads 2",
        "-n 2" + in("good") + cli + " --depth 5mm:1mm:1mm"}) {
    const CliResult r = Sh(Mpirun(ranks));
    EXPECT_EQ(r.code, 2) << r.err;
    std::size_t ours = 0;
    for (std::size_t p = r.err.find("hrimpact: "); p != std::string::npos;
         p = r.err.find("hrimpact: ", p + 1))
      ++ours;
    EXPECT_EQ(ours, 1u) << r.err;
    if (ranks.find("/bad ") != std::string::npos)  // named by its rank and its file
      EXPECT_NE(r.err.find("rank 1: p.toml:2:6:"), std::string::npos) << r.err;
    EXPECT_EQ(Entries(dir), files) << r.err;
  }
  // Ranks that read different (valid) inputs would mix two sweeps: refused.
  const CliResult r = Sh(Mpirun("-n 1" + in("good") + cli + " : -n 1" + in("other") + cli));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("do not run the same sweep"), std::string::npos) << r.err;
  EXPECT_EQ(Entries(dir), files);
  fs::remove_all(dir);
}

// A rank given another command, or other arguments, stops every rank before any work
// with one message naming it (rank 0 never waits for it); a job of several ranks runs
// only sweep.
TEST(SweepMpi, RanksRunningAnotherCommandAllStopWithOneMessage) {
  const fs::path dir = testing::TempDir("mpi_other_command");
  const fs::path out = dir / "out.csv";
  const std::string cli = std::string(HRIMPACT_CLI) + " ";
  const std::string sweep = cli + kGrid + " --output " + out.string();
  const std::string simulate = cli + "simulate --model pmla --depth 20mm --decel 3";
  struct Case {
    std::string ranks, says;
  };
  for (const Case& c :
       {Case{"-n 1 " + sweep + " : -n 1 " + simulate,
             "the ranks do not run the same command: rank 1 runs `hrimpact simulate --model "
             "pmla --depth 20mm --decel 3`, rank 0 `hrimpact sweep"},
        Case{"-n 2 " + sweep + " : -n 1 " + sweep + " --chunk 3",
             "the ranks do not run the same command: rank 2 runs `hrimpact sweep"},
        Case{"-n 1 " + simulate + " : -n 1 " + sweep, "rank 1 runs `hrimpact sweep"},
        Case{"-n 2 " + simulate, "only `sweep` shares its work over ranks"}}) {
    const CliResult r = Sh("timeout 120 " + Mpirun(c.ranks));
    EXPECT_EQ(r.code, 2) << c.ranks << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(testing::Count(r.err, "hrimpact: "), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(Entries(dir), std::vector<std::string>{}) << c.ranks;
  }
  // --threads may differ: a rank's share of its node.
  const CliResult r = Sh(Mpirun("-n 1 " + sweep + " --threads 1 : -n 1 " + sweep + " --threads 2"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out.csv"});
  fs::remove_all(dir);
}

TEST(SweepMpi, AKilledOrTerminatedRankLeavesNoOutputAndFails) {
  const fs::path dir = testing::TempDir("mpi_kill");
  struct Case {
    int victim, sig;
  };
  for (const Case c : {Case{1, SIGKILL}, Case{0, SIGKILL}, Case{0, SIGTERM}, Case{-1, SIGTERM}}) {
    const int st = KillMidway(Mpirun("-n 2 "), dir, c.victim, c.sig);
    EXPECT_FALSE(WIFEXITED(st) && WEXITSTATUS(st) == 0)
        << "rank " << c.victim << " signal " << c.sig << ": exit 0";
    EXPECT_EQ(Entries(dir), std::vector<std::string>{})
        << "rank " << c.victim << " signal " << c.sig << ": output or temporary file left";
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  fs::remove_all(dir);
}

#endif  // HRIMPACT_MPIEXEC

}  // namespace
}  // namespace hrimpact
