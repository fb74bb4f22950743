// hrimpact sweep: files independent of the thread count, bad flags exit 2, progress on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "test_files.hpp"

namespace hrimpact {
namespace {

using testing::Slurp;

int RunCli(const std::string& args, std::string* err = nullptr) {
  const std::string errf = ::testing::TempDir() + "sweep_cli_err_" + std::to_string(::getpid()) +
                           ".txt";  // ctest -j: one per process
  const int rc = std::system((std::string(HRIMPACT_CLI) + " " + args + " 2>" + errf).c_str());
  if (err) {
    std::ifstream in(errf);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The output files of `args` run with 1 and with 2 threads.
std::pair<std::string, std::string> OneAndTwoThreads(const std::string& args,
                                                     const std::string& stem) {
  const std::string dir = ::testing::TempDir();
  const std::string f1 = dir + stem + "_t1.csv", f2 = dir + stem + "_t2.csv";
  EXPECT_EQ(RunCli(args + " --threads 1 --output " + f1), 0);
  EXPECT_EQ(RunCli(args + " --threads 2 --output " + f2), 0);
  return {Slurp(f1), Slurp(f2)};
}

TEST(SweepCli, ThreadsOneAndTwoWriteIdenticalFiles) {
  const auto [a, b] = OneAndTwoThreads(
      "sweep --model human --depth 10mm:30mm:10mm --decel 1:5:1 --set Kr=8000:10000:1000 "
      "--set K1=0.5 --quiet",
      "sweep");
  EXPECT_EQ(a, b);
  std::istringstream in(a);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header,
            "index,model,contact,depth,decel,Kr,v_init,t_imp,peak_force,t_peak_force,peak_vel,"
            "max_disp,final_force,final_disp,max_rotation,switches,steps,rhs_evals,status,valid,"
            "in_domain");
  int n = 0;
  while (std::getline(in, line)) {
    EXPECT_NE(line.find(",human,bilateral,"), std::string::npos);
    EXPECT_EQ(line.substr(line.size() - 7), ",ok,1,1");  // valid, on the experiments' grid
    ++n;
  }
  EXPECT_EQ(n, 3 * 5 * 3);
}

TEST(SweepCli, RandomIndependentOfThreads) {
  const auto [a, b] = OneAndTwoThreads(
      "sweep --model pmla --depth 5mm:30mm --decel 1:5 --set br=10:30 --random 50 --seed 3 "
      "--contact unilateral --quiet",
      "sweep_random");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find(",pmla,unilateral,"), std::string::npos);
}

TEST(SweepCli, BadInputExitsTwoNamingTheFlag) {
  std::string err;
  EXPECT_EQ(RunCli("sweep --model pmla --depth 5mm:30mm --decel 1:5:1 --quiet", &err), 2);
  EXPECT_NE(err.find("--depth"), std::string::npos) << err;
  EXPECT_EQ(RunCli("sweep --model pmla --depth 5mm --decel 1:5:1 --set Kq=1:2:1 --quiet", &err), 2);
  EXPECT_NE(err.find("Kq"), std::string::npos) << err;
  EXPECT_EQ(
      RunCli("sweep --model pmla --depth 5mm --decel 1 --output /nonexistent/x.csv --quiet", &err),
      2);
  EXPECT_NE(err.find("--output"), std::string::npos) << err;
  EXPECT_EQ(RunCli("sweep --model pmla --depth 5mm --decel 1 --threads -1 --quiet", &err), 2);
  EXPECT_NE(err.find("--threads"), std::string::npos) << err;
}

TEST(SweepCli, ProgressOnStderr) {
  std::string err;
  const std::string f = ::testing::TempDir() + "sweep_p.csv";
  ASSERT_EQ(RunCli("sweep --model pmla --depth 20mm --decel 1:3:1 --threads 1 --output " + f, &err),
            0);
  EXPECT_NE(err.find("3 / 3 scenarios"), std::string::npos) << err;
}

}  // namespace
}  // namespace hrimpact
