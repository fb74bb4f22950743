#include "signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>

#include "hrimpact/util/file_io.hpp"
#include "util/message_text.hpp"

namespace hrimpact::cli {

void InstallSignalExit() {
  ::signal(SIGXFSZ, SIG_IGN);
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    temps::Mutex().lock();  // held until _exit: no commit starts after this point
    temps::RemoveAllLocked();
    ::_exit(128 + sig);
  }).detach();
}

void PrintMessage(std::string_view prefix, std::string_view message) {
  const std::string line =
      "hrimpact: " + std::string(prefix) + detail::ShownInMessage(message, 4000, true) + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
}

int FinishStdout(int code) {
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int err = errno;
    PrintMessage("cannot write to standard output: ", err ? std::strerror(err) : "write error");
    return 2;
  }
  return code;
}

}  // namespace hrimpact::cli
