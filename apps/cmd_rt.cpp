// hrimpact rt: the lab bridge to a RealtimeSession. Ticks `t,s[,v]` from stdin (one CSV
// line each) or UDP (one datagram each, replied to the sender); one CSV line per tick out.
// Every input is either a tick (answered, its status in the line) or refused whole
// (malformed: too long, a control byte, not t,s[,v]); the loop keeps no per-tick memory.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/util/error.hpp"
#include "rt_timing.hpp"
#include "util/message_text.hpp"

namespace hrimpact::cli {
namespace {

// The signal that stops the loop (0: none). The tool's exit is 128 + it, as every command.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnStopSignal(int sig) { g_signal = sig; }

struct RtArgs : ModelFlags, RenderFlags {
  std::string udp, method, robot_mass;
};

std::string Header(ModelKind kind) {
  return kind == ModelKind::kPmla
             ? "t,force,render_force,peak_force,x,disp,vel,status,phi,omega,mode\n"
             : "t,force,render_force,peak_force,x,disp,vel,status,phi1,omega1,phi2,omega2,"
               "mode1,mode2\n";
}

std::string Line(ModelKind kind, const TickResult& r, std::string_view status) {
  std::string out = fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{}", r.t,
                                r.force, r.render_force, r.peak_force, r.x, r.disp, r.vel, status);
  if (kind == ModelKind::kPmla)
    fmt::format_to(std::back_inserter(out), ",{:.12g},{:.12g},{}\n", r.phi1, r.omega1, r.mode1);
  else
    fmt::format_to(std::back_inserter(out), ",{:.12g},{:.12g},{:.12g},{:.12g},{},{}\n", r.phi1,
                   r.omega1, r.phi2, r.omega2, r.mode1, r.mode2);
  return out;
}

std::string TooLong(std::size_t bytes) {
  return fmt::format("{} bytes, longer than the {} bytes of a tick", bytes, kMaxTickTextBytes);
}

// The bridge's loop state: the session, the previous tick (for a backward difference),
// the latest answer (a malformed input is answered with its figures) and the counts and
// compute times of the summary.
struct Bridge {
  ModelKind kind;
  RealtimeSession session;
  bool have_prev = false;
  double t_prev = 0, s_prev = 0;
  TickResult last{};
  long long ticks = 0, refused = 0, malformed = 0;
  TickTimes us{};
  int write_errno = 0;  // the first write error on stdout

  // One line on stderr, every byte from the input escaped.
  static void Warn(std::string_view where, std::string_view what) {
    const std::string line = "hrimpact rt: " + detail::ShownInMessage(where, 200) + ": " +
                             detail::ShownInMessage(what, 600, true) + "\n";
    std::fwrite(line.data(), 1, line.size(), stderr);
  }

  // The answer to one input (a line or datagram of `bytes` bytes whose first bytes are
  // `text`, `where` naming it in messages); `tick` false when it was malformed.
  std::string Handle(std::string_view text, std::size_t bytes, std::string_view where, bool& tick) {
    TickText in;
    const std::string why = bytes > kMaxTickTextBytes ? TooLong(bytes) : ParseTickText(text, in);
    tick = why.empty();
    if (!tick) {
      ++malformed;
      Warn(where, "malformed tick: " + why + " (refused)");
      return Line(kind, last, "malformed");
    }
    double v = in.v;
    if (!in.has_v) v = have_prev && in.t > t_prev ? (in.s - s_prev) / (in.t - t_prev) : 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    const TickResult r = session.Step(in.t, in.s, v);
    us.Add(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++ticks;
    last = r;
    if (r.status == TickStatus::kOk || r.status == TickStatus::kFirst) {
      have_prev = true;
      t_prev = in.t;
      s_prev = in.s;
    } else {
      ++refused;
      Warn(where, fmt::format("tick t = {:.9g} refused ({}): {}", in.t, TickStatusName(r.status),
                              session.RefusalReason(r, in.t, in.s, v)));
    }
    return Line(kind, r, TickStatusName(r.status));
  }

  // Writes to stdout at once (no buffer to lose); false, with the reason kept, on error.
  bool Write(std::string_view text) {
    while (!text.empty() && write_errno == 0) {
      const ssize_t n = ::write(STDOUT_FILENO, text.data(), text.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        write_errno = n < 0 ? errno : EIO;
        break;
      }
      text.remove_prefix(static_cast<std::size_t>(n));
    }
    return write_errno == 0;
  }

  bool Running() const { return g_signal == 0 && write_errno == 0; }

  // The summary on stderr; then the exit the loop's end asks for.
  void Finish() {
    const TickQuantiles q = us.Quantiles();
    std::fprintf(stderr,
                 "hrimpact rt: %lld ticks, %lld refused, %lld malformed; tick compute time p50 "
                 "%.2f us, p99 %.2f us, p99.9 %.2f us, max %.2f us\n",
                 ticks, refused, malformed, q.p50, q.p99, q.p999, q.max);
    if (write_errno != 0)
      throw CliExit(2,
                    fmt::format("cannot write to standard output: {}", std::strerror(write_errno)));
    if (g_signal != 0) throw CliExit(128 + g_signal, "");
  }
};

bool LooksLikeHeader(std::string_view line) {
  return !line.empty() && (line.front() == 't' || line.front() == 'T');
}

// Reads one line of stdin without its '\n': its first kMaxTickTextBytes + 1 bytes into
// `line` (a longer line is read to its end and only counted), its length in `bytes`.
// False at the end of the input or when a signal stops the loop.
bool ReadLine(std::string& line, std::size_t& bytes) {
  line.clear();
  bytes = 0;
  for (;;) {
    const int c = getc_unlocked(stdin);
    if (c == EOF) {
      if (std::ferror(stdin) && errno == EINTR && g_signal == 0) {
        std::clearerr(stdin);
        continue;
      }
      return bytes > 0 && g_signal == 0;
    }
    if (c == '\n') return true;
    if (line.size() <= kMaxTickTextBytes) line.push_back(static_cast<char>(c));
    ++bytes;
  }
}

void RunStdin(Bridge& b) {
  if (!b.Write(Header(b.kind))) return;
  std::string line;
  line.reserve(kMaxTickTextBytes + 1);
  std::size_t bytes = 0;
  long long line_no = 0;
  while (b.Running() && ReadLine(line, bytes)) {
    ++line_no;
    if (line_no == 1 && bytes <= kMaxTickTextBytes && LooksLikeHeader(line)) continue;
    if (bytes <= kMaxTickTextBytes && line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    bool tick;
    const std::string reply = b.Handle(line, bytes, fmt::format("stdin:{}", line_no), tick);
    if (tick) b.Write(reply);  // a malformed line is skipped
  }
}

// The UDP port of --udp HOST:PORT: a number in 1..65535.
std::string UdpPort(const std::string& where, std::string& host) {
  const auto colon = where.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw InputError(fmt::format("--udp: '{}' is not HOST:PORT", detail::ShownInMessage(where)));
  host = where.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')  // [::1]:PORT
    host = host.substr(1, host.size() - 2);
  const std::string port = where.substr(colon + 1);
  long n = 0;
  const auto [p, ec] = std::from_chars(port.data(), port.data() + port.size(), n);
  if (port.empty() || ec != std::errc() || p != port.data() + port.size() || n < 1 || n > 65535)
    throw InputError(
        fmt::format("--udp: port '{}' is not a number in 1..65535", detail::ShownInMessage(port)));
  return port;
}

void RunUdp(Bridge& b, const std::string& where) {
  std::string host;
  const std::string port = UdpPort(where, host);
  addrinfo hints{}, *ai = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &ai) != 0 || !ai)
    throw InputError(fmt::format("--udp: cannot resolve '{}'", detail::ShownInMessage(where)));
  const int fd = socket(ai->ai_family, ai->ai_socktype, ai->ai_protocol);
  if (fd < 0 || bind(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
    const int err = errno;
    freeaddrinfo(ai);
    if (fd >= 0) close(fd);
    throw InputError(fmt::format("--udp: cannot bind {} ({})", detail::ShownInMessage(where),
                                 std::strerror(err)));
  }
  freeaddrinfo(ai);
  std::fprintf(stderr, "hrimpact rt: listening on udp %s\n", detail::ShownInMessage(where).c_str());
  if (!b.Write(Header(b.kind))) {
    close(fd);
    return;
  }
  char buf[kMaxTickTextBytes + 1];
  long long packet = 0;
  while (b.Running()) {
    sockaddr_storage from{};
    socklen_t len = sizeof from;
    // MSG_TRUNC: the datagram's whole length, so that a longer one is refused, not cut.
    const ssize_t n =
        recvfrom(fd, buf, sizeof buf, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      Bridge::Warn("udp", fmt::format("receive failed: {}", std::strerror(errno)));
      break;
    }
    ++packet;
    const auto bytes = static_cast<std::size_t>(n);
    const std::string_view text(buf, std::min(bytes, sizeof buf));
    if (packet == 1 && bytes <= kMaxTickTextBytes && LooksLikeHeader(text)) continue;
    bool tick;
    const std::string reply = b.Handle(text, bytes, fmt::format("packet {}", packet), tick);
    sendto(fd, reply.data(), reply.size(), 0, reinterpret_cast<sockaddr*>(&from), len);
    if (tick) b.Write(reply);  // stdout has the ticks; a malformed packet only its reply
  }
  close(fd);
}

}  // namespace

void RegisterRt(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "rt", "Real-time session: ticks t,s[,v] from stdin or UDP in, force and state out");
  auto a = std::make_shared<RtArgs>();
  AddModelFlags(cmd, *a);
  AddRenderFlags(cmd, *a, "none");
  AddMethodFlag(cmd, a->method);
  cmd->add_option("--udp", a->udp, "HOST:PORT: one datagram per tick, replied to the sender");
  // Taken to be refused by the session's own check (its robot is driven, prescribed),
  // rather than as an unknown flag.
  cmd->add_option("--robot-mass", a->robot_mass, "not available: the driven robot is prescribed");
  cmd->callback([a] {
    const ModelKind kind = a->Kind();
    RealtimeConfig cfg;
    cfg.params = a->Params();
    cfg.contact = a->ContactLaw();
    ApplyRenderFlags(*a, cfg.haptic_scale, cfg.force_max, cfg.options.rtol);
    ApplyMethodFlag(a->method, cfg.options.method);
    if (!a->robot_mass.empty()) {
      cfg.motion.robot_mass = ParseQuantity(a->robot_mass, Quantity::kMass, "--robot-mass");
      WithFlags([&] { RealtimeSession{cfg}; });
    }
    if (!a->udp.empty()) {
      std::string host;
      UdpPort(a->udp, host);  // bad input before anything is written
    }
    Bridge b{kind, RealtimeSession(cfg)};
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;  // no SA_RESTART: a blocking read returns, the summary prints
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGHUP, &sa, nullptr);
    ::signal(SIGPIPE, SIG_IGN);  // a closed stdout is a write error with its reason
    if (a->udp.empty())
      RunStdin(b);
    else
      RunUdp(b, a->udp);
    b.Finish();
  });
}

}  // namespace hrimpact::cli
