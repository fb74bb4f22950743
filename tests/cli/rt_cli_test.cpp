// hrimpact rt: stdin replay of a profile equals `simulate --motion profile` at the knots;
// UDP loopback with malformed and late packets gets one reply per packet.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact::testing {
namespace {

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(RtCli, ReplayOfKnotsEqualsSimulateProfile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hrimpact_rt_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto prof = dir / "p.csv";
  {
    std::ofstream f(prof);
    f << "t,s,v\n";
    for (int i = 0; i <= 150; ++i) {
      const double t = i * 1e-3;
      f << t << "," << 0.28 * t - 1.5 * t * t << "," << 0.28 - 3.0 * t << "\n";
    }
  }
  const CliResult sim = RunCli(
      "simulate --model human --contact unilateral --motion profile "
      "--profile " +
      prof.string() + " --t-end 0.15 --dt 1ms --output " + (dir / "sim.csv").string() +
      " --metrics-json");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const double peak = nlohmann::json::parse(sim.out)["peak_force"].get<double>();
  const CliResult rt = RunCli("rt --model human --contact unilateral < " + prof.string());
  ASSERT_EQ(rt.code, 0) << rt.err;
  std::ifstream sf(dir / "sim.csv");
  std::stringstream ss;
  ss << sf.rdbuf();
  const auto srows = CsvRows(ss.str()), rrows = CsvRows(rt.out);
  ASSERT_EQ(rrows.size(), 152u);  // header + 151 ticks
  EXPECT_EQ(rrows[0][0], "t");
  EXPECT_EQ(rrows[0][3], "peak_force");
  ASSERT_EQ(srows.size(), 152u);
  double rt_peak = -1e300;
  for (std::size_t i = 1; i < rrows.size(); ++i) {
    const double f_rt = std::stod(rrows[i][1]), f_sim = std::stod(srows[i][2]);
    EXPECT_NEAR(f_rt, f_sim, 1e-6 * std::max(1.0, std::abs(f_sim))) << "tick " << i;
    EXPECT_NEAR(std::stod(rrows[i][5]), std::stod(srows[i][8]), 1e-6) << "disp " << i;
    EXPECT_EQ(rrows[i][7], i == 1 ? "first" : "ok");
    rt_peak = std::max(rt_peak, std::stod(rrows[i][3]));
  }
  EXPECT_NEAR(rt_peak, peak, 1e-6 * peak);
  EXPECT_NE(rt.err.find("151 ticks, 0 refused, 0 malformed"), std::string::npos) << rt.err;
  std::filesystem::remove_all(dir);
}

TEST(RtCli, MalformedLinesAreReportedAndSkipped) {
  const auto in = std::filesystem::temp_directory_path() /
                  ("hrimpact_rt_bad_" + std::to_string(getpid()) + ".csv");
  std::ofstream(in) << "t,s,v\n0,0,0.2\n0.001,0.0002\nabc\n0.001,0.0003,0.2\n0.002,0.0004,0.2\n";
  const CliResult r = RunCli("rt --model pmla < " + in.string());
  std::filesystem::remove(in);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("stdin:4: malformed tick"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stdin:5: tick t = 0.001 refused (late)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 ticks, 1 refused, 1 malformed"), std::string::npos) << r.err;
}

TEST(RtCli, UdpLoopbackRepliesToEveryPacket) {
  // A free port: bind to 0, read it back, release it.
  int probe = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  getsockname(probe, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  close(probe);

  const pid_t pid = fork();
  if (pid == 0) {
    const std::string where = "127.0.0.1:" + std::to_string(port);
    std::freopen("/dev/null", "w", stdout);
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
  char buf[2048];
  // Wait for the bridge to listen: a tick before contact (s < 0) until one is answered.
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    const std::string first = "0,-0.001,0.2";
    sendto(fd, first.data(), first.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
    up = recv(fd, buf, sizeof buf, 0) > 0;
  }
  ASSERT_TRUE(up);
  int replies = 0, malformed = 0, late = 0, ok = 0;
  for (int k = 1; k <= 1000; ++k) {
    std::string msg;
    if (k % 97 == 0)
      msg = "garbage," + std::to_string(k);
    else if (k % 89 == 0)
      msg = "0.0000001,0,0";  // long past: late
    else
      msg = std::to_string(k * 1e-3) + "," + std::to_string(-0.001 + 0.2 * k * 1e-3) + ",0.2";
    sendto(fd, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
    const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) continue;
    buf[n] = 0;
    ++replies;
    const std::string reply(buf);
    if (reply.find(",malformed,") != std::string::npos)
      ++malformed;
    else if (reply.find(",late,") != std::string::npos)
      ++late;
    else if (reply.find(",ok,") != std::string::npos)
      ++ok;
  }
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  close(fd);
  EXPECT_EQ(replies, 1000);
  EXPECT_EQ(malformed, 10);
  EXPECT_EQ(late, 11);
  EXPECT_EQ(ok, 1000 - 10 - 11);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << st;  // ended by SIGINT
}

TEST(MotionCli, SweepOverReactiveParameters) {
  const CliResult r = RunCli(
      "sweep --model pmla --motion reactive --speed 0.2:0.3:0.05 --detect-force 20N:40N:10N "
      "--latency 0:10ms:10ms --brake 3 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = CsvRows(r.out);
  ASSERT_EQ(rows.size(), 1u + 3 * 3 * 2);
  const auto& h = rows[0];
  EXPECT_EQ(h[3], "speed");
  EXPECT_EQ(h[4], "detect_force");
  EXPECT_EQ(h[5], "latency");
  EXPECT_EQ(h[6], "brake");
  EXPECT_EQ(h[h.size() - 3], "stop_depth");
  EXPECT_EQ(h[h.size() - 2], "valid");
  EXPECT_EQ(h.back(), "in_domain");
  // Each row equals simulate with the same motion.
  const auto& row = rows[10];  // index 9: speed 0.25, detect 30 N, latency 10 ms
  EXPECT_NEAR(std::stod(row[3]), 0.25, 1e-12);
  EXPECT_NEAR(std::stod(row[5]), 0.01, 1e-12);
  const CliResult s =
      RunCli("simulate --model pmla --motion reactive --speed " + row[3] + " --detect-force " +
             row[4] + " --latency " + row[5] + " --brake 3 --rtol 1e-6 --metrics-json");
  ASSERT_EQ(s.code, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_NEAR(std::stod(row[row.size() - 3]), j["stop_depth"].get<double>(), 1e-12);
  EXPECT_NEAR(std::stod(row[row.size() - 4]), j["t_detect"].get<double>(), 1e-12);
  // decel inputs are refused for a reactive sweep, and the reactive ones for decel.
  EXPECT_EQ(RunCli("sweep --model pmla --motion reactive --speed 0.2 --detect-force 20 "
                   "--brake 3 --depth 20mm")
                .code,
            2);
  EXPECT_EQ(RunCli("sweep --model pmla --depth 20mm --decel 3 --latency 10ms").code, 2);
}

TEST(MotionCli, SimulateReactiveFlagsAndErrors) {
  const CliResult r = RunCli(
      "simulate --model human --motion reactive --speed 250mm/s --detect-force 0.03kN "
      "--latency 10ms --brake 3 --metrics-json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["motion"], "reactive");
  EXPECT_DOUBLE_EQ(j["speed"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["detect_force"].get<double>(), 30.0);
  EXPECT_NEAR(j["t_react"].get<double>() - j["t_detect"].get<double>(), 0.01, 1e-15);
  EXPECT_TRUE(j["warnings"].is_array());
  const CliResult nd = RunCli(
      "simulate --model pmla --motion reactive --speed 0.2 --detect-force 5kN --brake 3 "
      "--metrics-json");
  ASSERT_EQ(nd.code, 0) << nd.err;
  const auto jn = nlohmann::json::parse(nd.out);
  EXPECT_TRUE(jn["t_detect"].is_null());
  EXPECT_NE(jn["warnings"].dump().find("not detected"), std::string::npos);
  EXPECT_EQ(RunCli("simulate --model pmla --motion reactive --speed 0.2 --brake 3").code, 2);
  EXPECT_EQ(RunCli("simulate --model pmla --motion warp --decel 3 --depth 2cm").code, 2);
  EXPECT_EQ(RunCli("simulate --model pmla --motion profile --profile /nonexistent.csv").code, 2);
}

}  // namespace
}  // namespace hrimpact::testing
