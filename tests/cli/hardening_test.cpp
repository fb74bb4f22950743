// The tool's contract against hostile inputs and environments (docs/robustness.md):
// no gnuplot code from labels, outputs never replace what is not a regular file nor an
// input, bounded non-blocking reads, signal exits that leave old-or-new outputs and no
// temp files, stdout write errors reported, every echoed byte escaped, one check per
// quantity.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"

extern char** environ;

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunCli;
using testing::RunShell;
using testing::SomeoneWritesIn;
using testing::TempDir;
using testing::WriteText;

const std::string kCli = HRIMPACT_CLI;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Q(const fs::path& p) {  // a shell word
  std::string q = "'";
  for (char c : p.string()) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Every path under `dir` whose name contains `what`.
std::vector<std::string> Find(const fs::path& dir, const std::string& what) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(what) != std::string::npos)
      out.push_back(it->path().string());
  return out;
}

// Files the injected commands would create: their names start with PWN (the crafted
// folder and file names only contain it).
std::vector<std::string> Planted(const fs::path& dir) {
  std::vector<std::string> out;
  for (const std::string& p : Find(dir, "PWN"))
    if (fs::path(p).filename().string().rfind("PWN", 0) == 0) out.push_back(p);
  return out;
}

// Temp files the tool may leave: its ".NAME.tmp.XXXXXX" files and folders.
std::vector<std::string> Temps(const fs::path& dir) { return Find(dir, ".tmp"); }

// A synthetic PMLA campaign and its parameter file in `dir`.
void MakeCampaign(const fs::path& dir) {
  const CliResult r = RunCli("synth --model pmla --out " + Q(dir / "c") +
                             " --depths 10mm,20mm --decels 2,3 --duration 0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  const CliResult p = RunCli("params --model pmla > " + Q(dir / "p.toml"));
  ASSERT_EQ(p.code, 0) << p.err;
}

// ---- 1. gnuplot injection ------------------------------------------------------------

TEST(HardeningGnuplot, EveryByteOfALabelIsInertInGnuplot) {
  const fs::path dir = TempDir("gp_bytes");
  std::string evil =
      "T`touch PWN1` @formats \"`touch PWN2`\" '`touch PWN3`' \\\n"
      "system(\"touch PWN4\")\n`touch PWN5`; set output 'PWN6'\\";
  for (int c = 0; c < 256; ++c) evil += static_cast<char>(c);
  plot::Figure f;
  f.name = "evil";
  f.title = evil;
  plot::LineChart chart;
  chart.xlabel = evil;
  chart.ylabel = evil;
  chart.series.push_back({.label = evil, .x = {0, 1}, .y = {0, 1}});
  f.body = chart;
  plot::RenderOptions o;
  o.png = false;
  const plot::Rendered r = plot::Render(f, dir.string(), o);
  EXPECT_TRUE(fs::exists(r.svg));
  EXPECT_TRUE(Find(dir, "PWN").empty()) << Find(dir, "PWN")[0];
  EXPECT_TRUE(Temps(dir).empty());
  fs::remove_all(dir);
}

TEST(HardeningGnuplot, LabelLiteralIsOneSingleQuotedString) {
  for (const std::string& s :
       {std::string("a'b"), std::string("x\ny\r\x1b[2J"), std::string("\xff\xfe`ls`")}) {
    const std::string q = plot::GnuplotString(s, true);
    ASSERT_GE(q.size(), 2u);
    EXPECT_EQ(q.front(), '\'');
    EXPECT_EQ(q.back(), '\'');
    for (unsigned char c : q) EXPECT_FALSE(c < 0x20 || c == 0x7f) << q;
    const std::string inner = q.substr(1, q.size() - 2);
    for (std::size_t i = 0; i < inner.size(); ++i)
      if (inner[i] == '\'') {
        ASSERT_LT(i + 1, inner.size());
        EXPECT_EQ(inner[i + 1], '\'');
        ++i;
      }
  }
}

// Runs `report` on the campaign in `dir` with extra arguments; no PWN file may appear.
void ReportMustNotRunCode(const fs::path& dir, const std::string& campaign,
                          const std::string& extra) {
  const CliResult r = RunCli("report --campaign " + Q(campaign) + " --params " + Q(dir / "p.toml") +
                             " --out " + Q(dir / "out") + " --no-png --figures bars " + extra);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Planted(dir).empty()) << Planted(dir)[0];
  EXPECT_TRUE(Planted(fs::current_path()).empty());
  EXPECT_TRUE(Temps(dir).empty());
}

TEST(HardeningGnuplot, ReportRoutesRunNoCode) {
  const fs::path dir = TempDir("gp_routes");
  MakeCampaign(dir);
  // --section-title and --title.
  ReportMustNotRunCode(
      dir, (dir / "c").string(),
      "--section-title 'T`touch PWN_title`\"`touch PWN_t2`\"' --title 'x`touch PWN_t3`'");
  // Experiment name and subject from campaign.toml (backquotes, a newline + system()).
  std::string toml = Slurp(dir / "c" / "campaign.toml");
  std::string edited;
  std::istringstream lines(toml);
  for (std::string l; std::getline(lines, l);) {
    edited += l + "\n";
    if (l == "[[experiment]]")
      edited += "subject = \"S`touch PWN_subject`\\nsystem(\\\"touch PWN_sys\\\")\"\n";
  }
  WriteText(dir / "c" / "campaign.toml", edited);
  ReportMustNotRunCode(dir, (dir / "c").string(), "");
  // The campaign folder's name (the default section title).
  const fs::path evil_dir = dir / "c`touch PWN_folder`";
  fs::rename(dir / "c", evil_dir);
  ReportMustNotRunCode(dir, evil_dir.string(), "");
  // A --sweep file's name.
  const fs::path sweep = dir / "s`touch PWN_sweep`.csv";
  const CliResult s =
      RunCli("sweep --model pmla --depth 5mm:20mm:5mm --decel 1:3:1 --output " + Q(sweep));
  ASSERT_EQ(s.code, 0) << s.err;
  ReportMustNotRunCode(dir, evil_dir.string(), "--sweep " + Q(sweep));
  fs::remove_all(dir);
}

// ---- 2/3. outputs ---------------------------------------------------------------------

const std::string kSim = "simulate --model pmla --depth 20mm --decel 3 ";

TEST(HardeningOutput, FifoSymlinkAndDeviceOutputsAreRefusedNotReplaced) {
  const fs::path dir = TempDir("out_kinds");
  WriteText(dir / "victim", "precious");
  fs::create_symlink(dir / "victim", dir / "link.csv");
  ASSERT_EQ(::mkfifo((dir / "fifo.csv").c_str(), 0600), 0);
  for (const char* name : {"link.csv", "fifo.csv"}) {
    const CliResult r = RunShell("timeout 20 " + kCli + " " + kSim + "--output " + Q(dir / name));
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_TRUE(fs::is_fifo(dir / "fifo.csv"));
  EXPECT_EQ(Slurp(dir / "victim"), "precious");
  if (::geteuid() == 0) {  // a character device node (as /dev/null) in the temp folder
    ASSERT_EQ(::mknod((dir / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
    for (const char* cmd : {"simulate --model pmla --depth 20mm --decel 3",
                            "sweep --model pmla --depth 5mm:10mm:5mm --decel 1"}) {
      const CliResult r = RunCli(std::string(cmd) + " --output " + Q(dir / "null"));
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_NE(r.err.find("character device"), std::string::npos) << r.err;
      EXPECT_TRUE(fs::is_character_file(dir / "null"));
    }
  }
  EXPECT_TRUE(Temps(dir).empty());
  fs::remove_all(dir);
}

TEST(HardeningOutput, PlantedLinksAtTempNamesAreNotFollowed) {
  const fs::path dir = TempDir("out_planted");
  WriteText(dir / "victim", "precious");
  // The names a predictable scheme (".out.csv.tmpPID.N") would use, all links to the victim.
  for (int n = 0; n < 2000; ++n)
    fs::create_symlink(dir / "victim", dir / fmt::format(".out.csv.tmp{}.{}", ::getpid(), n));
  WriteFileAtomic((dir / "out.csv").string(), "new");
  EXPECT_EQ(Slurp(dir / "out.csv"), "new");
  EXPECT_EQ(Slurp(dir / "victim"), "precious");
  fs::remove_all(dir);
}

TEST(HardeningOutput, OutputThatIsAnInputIsRefused) {
  const fs::path dir = TempDir("out_is_in");
  MakeCampaign(dir);
  const std::string params = Slurp(dir / "p.toml");
  CliResult r = RunCli(kSim + "--params " + Q(dir / "p.toml") + " --output " + Q(dir / "p.toml"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is also an input"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(dir / "p.toml"), params);
  const std::string toml = Slurp(dir / "c" / "campaign.toml");
  const std::string csv = Slurp(dir / "c" / "h20_a3.csv");
  for (const char* target : {"c/campaign.toml", "c/h20_a3.csv"}) {
    r = RunCli("fit --campaign " + Q(dir / "c") + " --start " + Q(dir / "p.toml") +
               " --train h20_a3 --max-evals 2 --output " + Q(dir / target));
    EXPECT_EQ(r.code, 2) << target << ": " << r.err;
    EXPECT_NE(r.err.find("is also an input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(Slurp(dir / "c" / "campaign.toml"), toml);
  EXPECT_EQ(Slurp(dir / "c" / "h20_a3.csv"), csv);
  r = RunCli("sweep --model pmla --depth 5mm --decel 1 --params " + Q(dir / "p.toml") +
             " --output " + Q(dir / "p.toml"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(Slurp(dir / "p.toml"), params);
  fs::remove_all(dir);
}

// ---- 4/5. reads ------------------------------------------------------------------------

TEST(HardeningRead, FifoDeviceAndHugeInputsAreRefusedPromptly) {
  const fs::path dir = TempDir("read_kinds");
  MakeCampaign(dir);
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  // A FIFO nobody writes to: refused at once (timeout 20 would give 124).
  for (const std::string& args :
       {kSim + "--params " + Q(dir / "fifo"),
        "assess --model pmla --depth 20mm --decel 3 --region lower-arm --iso-data " +
            Q(dir / "fifo"),
        "report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") + " --out " +
            Q(dir / "o") + " --commands " + Q(dir / "fifo"),
        std::string("assess --model pmla --depth 20mm --decel 3 --region lower-arm --iso-data "
                    "/dev/zero")}) {
    const CliResult r = RunShell("timeout 20 " + kCli + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  }
  // A sweep CSV beyond the size bound (sparse: no disk used).
  {
    std::ofstream(dir / "huge.csv") << "";
    fs::resize_file(dir / "huge.csv", kMaxCsvFileBytes + 1);
    const CliResult r =
        RunCli("report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") + " --out " +
               Q(dir / "o") + " --sweep " + Q(dir / "huge.csv"));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("too large"), std::string::npos) << r.err;
  }
  // A campaign whose CSV is /dev/zero.
  std::string toml = Slurp(dir / "c" / "campaign.toml");
  fs::remove(dir / "c" / "h20_a3.csv");
  fs::create_symlink("/dev/zero", dir / "c" / "h20_a3.csv");
  const CliResult r = RunShell("timeout 20 " + kCli + " validate --campaign " + Q(dir / "c") +
                               " --params " + Q(dir / "p.toml"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(HardeningRead, FileContentIsNotEchoedAndPathsStayInTheCampaign) {
  const fs::path dir = TempDir("read_leak");
  MakeCampaign(dir);
  WriteText(dir / "secret",
            "root:$6$SECRETHASHSECRETHASH:19000:0:99999:7:::\n"
            "daemon:*:19000:0:99999:7:::\n");
  std::string toml = Slurp(dir / "c" / "campaign.toml");
  const std::string orig = toml;
  const auto p = toml.find("file = \"");
  ASSERT_NE(p, std::string::npos);
  // Inside the folder (a link to the secret): parsed, never echoed.
  fs::create_symlink(dir / "secret", dir / "c" / "s.csv");
  toml.replace(p, toml.find('\n', p) - p, "file = \"s.csv\"");
  WriteText(dir / "c" / "campaign.toml", toml);
  CliResult r = RunCli("validate --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("SECRET"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("root"), std::string::npos) << r.err;
  // Outside the folder: refused by the path rule.
  for (const std::string& f : {(dir / "secret").string(), std::string("../secret")}) {
    std::string t = orig;
    t.replace(p, t.find('\n', p) - p, "file = \"" + f + "\"");
    WriteText(dir / "c" / "campaign.toml", t);
    r = RunCli("validate --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("inside the campaign folder"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("SECRET"), std::string::npos) << r.err;
  }
  // A fit --json that is not JSON: its bytes are not quoted either.
  WriteText(dir / "c" / "campaign.toml", orig);
  r = RunCli("report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") + " --out " +
             Q(dir / "o") + " --fit " + Q(dir / "secret"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("SECRET"), std::string::npos) << r.err;
  // "." as a file: a folder, not "empty".
  r = RunCli(kSim + "--params " + Q(dir));
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// ---- 6. signals ------------------------------------------------------------------------

// Starts `hrimpact ARGS` (shell words); returns its pid.
pid_t Start(const std::string& args, const fs::path& err) {
  const std::string cmd = "exec " + kCli + " " + args + " >/dev/null 2>" + Q(err);
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

// Waits until the run writes in `dir` (a temp entry, or an unnamed file of its own open),
// at most 60 s.
bool WaitForTemp(const fs::path& dir, pid_t pid) {
  for (int i = 0; i < 6000; ++i) {
    if (!Temps(dir).empty() || SomeoneWritesIn(dir, pid)) return true;
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

int KillAndWait(pid_t pid, int sig) {
  ::kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

TEST(HardeningSignal, SweepInterruptedKeepsTheOldFileAndNoTemp) {
  const fs::path dir = TempDir("sig_sweep");
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    WriteText(dir / "sw.csv", "old\n");
    const pid_t pid = Start(
        "sweep --model pmla --depth 1mm:30mm:0.002mm --decel 1:5:0.5 --threads 1 "
        "--quiet --output " +
            Q(dir / "sw.csv"),
        dir / "err");
    ASSERT_TRUE(WaitForTemp(dir, pid)) << Slurp(dir / "err");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_EQ(KillAndWait(pid, sig), 128 + sig);
    EXPECT_EQ(Slurp(dir / "sw.csv"), "old\n");
    EXPECT_TRUE(Temps(dir).empty()) << Temps(dir)[0];
  }
  fs::remove_all(dir);
}

TEST(HardeningSignal, ReportAndSynthInterruptedAreOldOrNew) {
  const fs::path dir = TempDir("sig_multi");
  MakeCampaign(dir);
  // The report: an old report stays whole.
  fs::create_directories(dir / "out" / "figures");
  WriteText(dir / "out" / "report.html", "old report");
  WriteText(dir / "out" / "figures" / "heatmap1.svg", "old figure");
  pid_t pid = Start("report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") +
                        " --out " + Q(dir / "out"),
                    dir / "err");
  ASSERT_TRUE(WaitForTemp(dir, pid)) << Slurp(dir / "err");
  EXPECT_EQ(KillAndWait(pid, SIGINT), 130);
  // A gnuplot the report had started may still be finishing its figure: let it end, so
  // that its writing does not pass for the next run's.
  for (int i = 0; i < 1000 && (SomeoneWritesIn(dir) || !Temps(dir).empty()); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(Slurp(dir / "out" / "report.html"), "old report");
  EXPECT_EQ(Slurp(dir / "out" / "figures" / "heatmap1.svg"), "old figure");
  EXPECT_TRUE(Temps(dir).empty()) << Temps(dir)[0];
  // synth --out over an existing campaign: the old seed's files, or the new seed's.
  const std::string old_csv = Slurp(dir / "c" / "h20_a3.csv");
  pid = Start(
      "synth --model pmla --out " + Q(dir / "c") + " --seed 7 --rate 20000 --duration 2 --force",
      dir / "err");
  ASSERT_TRUE(WaitForTemp(dir, pid)) << Slurp(dir / "err");
  const int rc = KillAndWait(pid, SIGTERM);
  if (rc == 143) {
    EXPECT_EQ(Slurp(dir / "c" / "h20_a3.csv"), old_csv);
  } else {  // it had finished: the new campaign, whole
    EXPECT_EQ(rc, 0);
    EXPECT_NE(Slurp(dir / "c" / "h20_a3.csv"), old_csv);
  }
  EXPECT_TRUE(Temps(dir).empty()) << Temps(dir)[0];
  fs::remove_all(dir);
}

// A report whose gnuplot fails midway (exit 5) leaves the old report as it was.
TEST(HardeningSignal, ReportFailingMidwayReplacesNothing) {
  const fs::path dir = TempDir("report_exit5");
  MakeCampaign(dir);
  fs::create_directories(dir / "out");
  WriteText(dir / "out" / "report.html", "old report");
  // A gnuplot that answers --version and renders two figures, then fails.
  WriteText(dir / "gp.sh",
            "#!/bin/sh\n[ \"$1\" = --version ] && exec gnuplot --version\n"
            "n=$(cat " +
                Q(dir / "count") +
                " 2>/dev/null || echo 0)\n"
                "echo $((n+1)) > " +
                Q(dir / "count") +
                "\n"
                "[ $n -ge 2 ] && { echo 'line 1: boom' >&2; exit 1; }\n"
                "exec gnuplot \"$@\"\n");
  fs::permissions(dir / "gp.sh", fs::perms::owner_all);
  const CliResult r =
      RunCli("report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") + " --out " +
             Q(dir / "out") + " --gnuplot " + Q(dir / "gp.sh"));
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_EQ(Slurp(dir / "out" / "report.html"), "old report");
  EXPECT_FALSE(fs::exists(dir / "out" / "figures"));
  EXPECT_TRUE(Temps(dir).empty()) << Temps(dir)[0];
  fs::remove_all(dir);
}

// ---- 7. stdout -------------------------------------------------------------------------

TEST(HardeningStdout, WriteErrorsAreReported) {
  for (const std::string& args :
       {kSim + "--output -", kSim + "--metrics-json", std::string("params --model pmla"),
        std::string("iso speed --region lower-arm --robot-mass 10"),
        std::string("assess --model pmla --depth 20mm --decel 3 --region lower-arm")}) {
    const CliResult r = RunCli(args + " > /dev/full");
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("cannot write to standard output"), std::string::npos) << args << r.err;
  }
  // With SIGPIPE ignored, a closed pipe is a write error too.
  const fs::path dir = TempDir("stdout_pipe");
  const std::string cmd =
      "bash -c \"trap '' PIPE; " + kCli + " " + kSim + "--dt 0.00001 --output - 2>" +
      Q(dir / "err") + " | head -c 10 >/dev/null; echo \\${PIPESTATUS[0]} >" + Q(dir / "rc") + "\"";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(Slurp(dir / "rc"), "2\n");
  EXPECT_NE(Slurp(dir / "err").find("cannot write to standard output"), std::string::npos);
  fs::remove_all(dir);
}

// ---- 8. escaping -----------------------------------------------------------------------

void ExpectEscaped(const CliResult& r) {
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
  for (unsigned char c : r.err.substr(0, r.err.size() - 1))
    EXPECT_FALSE(c < 0x20 || c == 0x7f || c == 0xff) << "raw byte " << int(c) << " in " << r.err;
}

TEST(HardeningEscape, EchoedBytesAreEscaped) {
  const fs::path dir = TempDir("escape");
  // Raw bytes in single-quoted shell words (/bin/sh passes them as they are).
  for (const std::string& args :
       {std::string("simulate --model 'a\x1b[2Jb' --depth 20mm --decel 3"),
        kSim + "--contact 'x\ry\x7f'", kSim + "--set 'Kr\x1b=1'",
        std::string("simulate --model pmla --depth '20\nmm' --decel 3"),
        kSim + "--output '" + dir.string() + "/no\x1b]where/x.csv'",
        std::string("simulate '--bogus\x1b[31m'"), kSim + "'\xff\xfe'",
        std::string("assess --model pmla --depth 20mm --decel 3 --region 'lo\x1bwer'"),
        std::string(
            "sweep --model pmla --depth 5mm --decel 1 --region lower-arm --area '1\xc2\x9b'")})
    ExpectEscaped(RunCli(args));
  // A CSV header with ESC and 0xFF.
  MakeCampaign(dir);
  std::string csv = Slurp(dir / "c" / "h20_a3.csv");
  csv.replace(0, csv.find(','), "t\x1b[2J\xff");
  WriteText(dir / "c" / "h20_a3.csv", csv);
  ExpectEscaped(RunCli("validate --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml")));
  fs::remove_all(dir);
}

// ---- 9. one check per quantity ---------------------------------------------------------

TEST(HardeningValues, ExtremeValuesAreRefusedByEveryCommand) {
  const fs::path dir = TempDir("values");
  for (const std::string& args :
       {"synth --model pmla --out " + Q(dir / "s1") + " --depths 1e308",
        std::string("sweep --model pmla --depth 1e308 --decel 3"),
        std::string("sweep --model pmla --depth 20mm --decel 4.9e-324"),
        std::string("simulate --model pmla --depth 20mm --decel 4.9e-324"),
        "synth --model pmla --out " + Q(dir / "s2") + " --decels 4.9e-324",
        std::string("sweep --model pmla --depth 20mm --decel 3 --region lower-arm --area 0"),
        std::string("sweep --model pmla --depth 20mm --decel 3 --region lower-arm --area 4.9e-324"),
        std::string(
            "assess --model pmla --depth 20mm --decel 3 --region lower-arm --area 4.9e-324"),
        "synth --model pmla --out " + Q(dir / "s3") + " --noise-vel -1",
        "synth --model pmla --out " + Q(dir / "s4") + " --seed -1",
        std::string("sweep --model pmla --depth 5mm:10mm:5mm --decel 1 --random 3 --seed -1"),
        "validate --campaign " + Q(dir) + " --params x --filter-hz nan"}) {
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "s1"));
  fs::remove_all(dir);
}

// ---- 12. report messages ---------------------------------------------------------------

TEST(HardeningReport, NoPngSaysSvgAndMapsDrawThePressureLimitAndDomain) {
  const fs::path dir = TempDir("report_maps");
  MakeCampaign(dir);
  const fs::path sweep = dir / "sw.csv";
  ASSERT_EQ(
      RunCli("sweep --model pmla --depth 5mm:40mm:5mm --decel 1:6:1 --output " + Q(sweep)).code, 0);
  const CliResult r =
      RunCli("report --campaign " + Q(dir / "c") + " --params " + Q(dir / "p.toml") + " --out " +
             Q(dir / "out") + " --no-png --figures no --sweep " + Q(sweep) +
             " --region lower-arm --area 0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("PNG"), std::string::npos) << r.out;
  const std::string gp = Slurp(dir / "out" / "figures" / "heatmap1.gp");
  EXPECT_NE(gp.find("transient pressure limit x 0.2 cm^2"), std::string::npos);
  EXPECT_NE(gp.find("validated domain"), std::string::npos);
  const std::string html = Slurp(dir / "out" / "report.html");
  EXPECT_NE(html.find("pressure limit"), std::string::npos);
  EXPECT_EQ(html.find("SVG and PNG"), std::string::npos);
  EXPECT_TRUE(Temps(dir).empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrimpact
