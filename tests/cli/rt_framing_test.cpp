// hrimpact rt's framing and process contract: one maximum line/datagram length (a longer
// one refused whole), control bytes refused and escaped in messages, a status reply to a
// malformed datagram, exit 130/143 on SIGINT/SIGTERM, a write error reported at once, the
// UDP port range, and memory that does not grow with the number of ticks.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "cli_support.hpp"

namespace hrimpact::testing {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const std::string& name, const std::string& content) {
  const fs::path p =
      fs::temp_directory_path() / ("hrimpact_rtf_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(RtFraming, AnOverlongLineIsRefusedWholeNotSplit) {
  // Its tail alone would be a valid tick (stdio's 4 KiB lines used to act on it).
  const std::string line = std::string(5000, ' ') + "0.002,0.0004,0.2";
  const fs::path in = TempFile("long.csv", "0,0,0.2\n" + line + "\n0.001,0.0002,0.2\n");
  const CliResult r = RunCli("rt --model pmla < " + in.string());
  fs::remove(in);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Count(r.out, "\n"), 3) << r.out;  // header + 2 ticks
  EXPECT_EQ(r.out.find("0.002,"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("stdin:2: malformed tick: 5016 bytes, longer than the 1024 bytes"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("2 ticks, 0 refused, 1 malformed"), std::string::npos) << r.err;
}

TEST(RtFraming, ControlBytesRefuseATickAndAreEscapedInMessages) {
  const std::string bad1 = "0.001,0\x1b]0;pwned\x07,0.2";          // an OSC title sequence
  const std::string bad2 = std::string("0.001,0.0002\0,0.2", 17);  // a NUL inside
  const fs::path in = TempFile("ctl.csv", "0,0,0.2\n" + bad1 + "\n" + bad2 + "\n");
  const CliResult r = RunCli("rt --model pmla < " + in.string());
  fs::remove(in);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Count(r.out, "\n"), 2) << r.out;  // header + the first tick
  EXPECT_NE(r.err.find("stdin:2: malformed tick: control byte 0x1B"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stdin:3: malformed tick: control byte 0x00"), std::string::npos) << r.err;
  for (char c : r.err) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << r.err;
}

TEST(RtFraming, OutOfRangeTicksAreAnsweredWithTheLastGoodFigures) {
  const fs::path in = TempFile("huge.csv",
                               "0,-0.001,0.25\n0.001,-0.00075,0.25\n0.002,0,1e308\n"
                               "0.003,0,-2e307\n0.004,-0.00025,0.25\n");
  const CliResult r = RunCli("rt --model pmla --contact unilateral < " + in.string());
  fs::remove(in);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(Count(r.out, "0.001,0,0,0,-0.00075,0,0,out_of_range,"), 2) << r.out;
  EXPECT_NE(r.out.find("0.004,0,0,0,-0.00025,0,0,ok,"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("stdin:3: tick t = 0.002 refused (out_of_range): v = 1e+308 m/s is out "
                       "of range (|v| <= 10 m/s)"),
            std::string::npos)
      << r.err;
}

TEST(RtFraming, UdpPortOutsideOneTo65535IsBadInput) {
  for (const char* where : {"127.0.0.1:99999", "127.0.0.1:0", "127.0.0.1:-1", "127.0.0.1:http"}) {
    const CliResult r = RunCli(std::string("rt --model pmla --udp ") + where + " < /dev/null");
    EXPECT_EQ(r.code, 2) << where;
    EXPECT_NE(r.err.find("--udp: port"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << where;
  }
}

// The bridge reading a pipe that stays open; `out` its stdout.
struct Running {
  pid_t pid = -1;
  int to = -1;
};
Running Start(const char* out) {
  int p[2];
  EXPECT_EQ(pipe(p), 0);
  Running r;
  r.pid = fork();
  if (r.pid == 0) {
    dup2(p[0], STDIN_FILENO);
    close(p[1]);
    std::freopen(out, "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(HRIMPACT_CLI, HRIMPACT_CLI, "rt", "--model", "pmla", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(p[0]);
  r.to = p[1];
  return r;
}
// The exit status within `seconds`, or -1 (then the child is killed).
int Wait(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &st, WNOHANG) == pid) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

TEST(RtFraming, SigintAndSigtermExit130And143) {
  for (int sig : {SIGINT, SIGTERM}) {
    Running r = Start("/dev/null");
    const std::string tick = "0,0,0\n";
    ASSERT_EQ(write(r.to, tick.data(), tick.size()), static_cast<ssize_t>(tick.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // blocked reading
    kill(r.pid, sig);
    const int st = Wait(r.pid, 20);
    close(r.to);
    ASSERT_TRUE(WIFEXITED(st)) << "signal " << sig << ", status " << st;
    EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
  }
}

TEST(RtFraming, AWriteErrorOnStdoutEndsTheBridgeAtOnceWithItsReason) {
  // stdin stays open: the error must be found at the first write, not at the end.
  const CliResult r = RunShell("(echo 0,0,0; sleep 30) | " + std::string(HRIMPACT_CLI) +
                               " rt --model pmla > /dev/full");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("hrimpact: cannot write to standard output: No space left on device"),
            std::string::npos)
      << r.err;
}

TEST(RtFraming, UdpMalformedAndOverlongDatagramsGetAStatusReplyNeverANanRow) {
  int probe = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  getsockname(probe, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  close(probe);
  const fs::path out = TempFile("udp_out.csv", "");
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string where = "127.0.0.1:" + std::to_string(port);
    std::freopen(out.c_str(), "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(HRIMPACT_CLI, HRIMPACT_CLI, "rt", "--model", "pmla", "--contact", "unilateral", "--udp",
          where.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  timeval tv{0, 200000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  char buf[4096];
  auto ask = [&](const std::string& msg) {
    sendto(fd, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  };
  std::string first;
  for (int i = 0; i < 100 && first.empty(); ++i) first = ask("0,-0.001,0.2");
  ASSERT_NE(first.find(",first,"), std::string::npos) << first;
  const std::string good = ask("0.001,-0.0008,0.2");
  EXPECT_NE(good.find(",ok,"), std::string::npos) << good;
  // 3000 bytes whose front is a valid tick: refused whole, not cut and acted on.
  const std::string big = "0.002,-0.0006,0.2" + std::string(3000, ' ');
  for (const std::string& bad : {std::string("garbage,1"), big, std::string("0.002,0\0,0", 9)}) {
    const std::string reply = ask(bad);
    EXPECT_NE(reply.find(",malformed,"), std::string::npos) << reply;
    EXPECT_EQ(reply.find("nan"), std::string::npos) << reply;
    EXPECT_EQ(reply.substr(0, 6), "0.001,") << reply;  // the latest accepted tick's figures
  }
  EXPECT_NE(ask("0.002,-0.0006,0.2").find("0.002,"), std::string::npos);
  kill(pid, SIGINT);
  const int st = Wait(pid, 20);
  close(fd);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << st;
  std::ifstream f(out);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  fs::remove(out);
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("malformed"), std::string::npos) << text;
  EXPECT_EQ(Count(text, "\n"), 4) << text;  // header + 3 ticks
}

// The peak resident memory of `rt` fed `n` ticks at rest, in KiB.
long MaxRssKib(long n) {
  const fs::path in = fs::temp_directory_path() /
                      ("hrimpact_rtf_" + std::to_string(getpid()) + "_" + std::to_string(n));
  {
    std::FILE* f = std::fopen(in.c_str(), "w");
    for (long k = 0; k < n; ++k) std::fprintf(f, "%.3f,-0.001,0\n", k * 1e-3);
    std::fclose(f);
  }
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(in.c_str(), O_RDONLY);
    dup2(fd, STDIN_FILENO);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(HRIMPACT_CLI, HRIMPACT_CLI, "rt", "--model", "pmla", "--contact", "unilateral",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  rusage ru{};
  wait4(pid, &st, 0, &ru);
  fs::remove(in);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << st;
  return ru.ru_maxrss;
}

TEST(RtFraming, MemoryDoesNotGrowWithTheNumberOfTicks) {
  const long small = MaxRssKib(10000), large = MaxRssKib(1000000);
  // 8 bytes a tick would be 7.8 MiB more. The peak RSS also counts the executable's
  // pages, and how many of them a page fault maps depends on what other processes have
  // read into the page cache (the kernel's fault-around): under a parallel ctest the
  // two runs have differed by over 1 MiB with no heap growth. Allow 3 MiB.
  EXPECT_LT(large - small, 3 * 1024)
      << small << " KiB after 10^4 ticks, " << large << " KiB after 10^6";
}

}  // namespace
}  // namespace hrimpact::testing
