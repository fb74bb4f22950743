// Sweep chunks over MPI ranks: rank 0 hands chunks out on demand, writes them in order.
//
// Protocol (tags below): each rank's main thread talks, its worker threads compute.
// A worker rank asks for as many chunks as it keeps in flight (REQUEST n, twice its
// threads, so a thread never waits for the round trip), returns each as RESULT (which
// also asks for the next one) and stops at STOP. Rank 0 computes too, keeps finished
// chunks until all earlier ones are written (a reorder window bounded in chunks and in
// bytes) and hands out chunks only while the window has room. The main threads poll
// with short sleeps: OpenMPI's blocking receive would spin a core the workers need.
#include "sweep_dist.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "sweep_parts.hpp"
#include "util/message_text.hpp"

#ifdef HRIMPACT_WITH_MPI
#include <mpi.h>
#endif

namespace hrimpact::cli {
namespace {

// Set by the MPI launchers (OpenMPI's mpirun, PMIx under srun, MPICH's hydra).
int LauncherEnv(const char* ompi, const char* pmix, const char* pmi) {
  for (const char* name : {ompi, pmix, pmi})
    if (const char* v = name ? std::getenv(name) : nullptr) return std::atoi(v);
  return -1;
}
bool StartedByLauncher() {
  return LauncherEnv("OMPI_COMM_WORLD_SIZE", nullptr, "PMI_SIZE") > 0 ||
         std::getenv("PMIX_RANK") != nullptr;
}

const MpiJob* g_job = nullptr;  // the job main() made

// The command line as every rank must run it (without --threads), and as shown.
std::pair<std::string, std::string> CommandWords(const std::vector<std::string>& args) {
  std::string words, shown;
  for (std::size_t i = 0; i < args.size(); ++i) {
    shown += (i ? " " : "") + args[i];
    if (args[i] == "--threads" && i + 1 < args.size()) {
      shown += " " + args[++i];
      continue;
    }
    if (args[i].rfind("--threads=", 0) == 0) continue;
    words += args[i];
    words += '\0';
  }
  return {words, detail::ShownInMessage(shown, 160)};
}

}  // namespace

const MpiJob& MpiJob::Current() {
  if (!g_job) throw std::logic_error("no MPI job: main() makes it");
  return *g_job;
}

bool IsSecondaryRank() {
  return StartedByLauncher() && LauncherEnv("OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK") > 0;
}

std::pair<int, std::string> ExitOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    return {2, x.what()};
  } catch (const CliExit& x) {
    return {x.code, x.what()};
  } catch (const std::exception& x) {
    return {4, fmt::format("internal error: {}", x.what())};
  } catch (...) {
    return {4, "internal error"};
  }
}

#ifndef HRIMPACT_WITH_MPI

MpiJob::MpiJob() {
  if (!StartedByLauncher() || LauncherEnv("OMPI_COMM_WORLD_SIZE", nullptr, "PMI_SIZE") <= 1) {
    g_job = this;
    return;
  }
  // Every rank would run the whole command: refuse, from rank 0 only.
  if (LauncherEnv("OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK") > 0) throw CliExit(2, "");
  throw InputError(
      "this hrimpact was built without MPI (rebuild with libopenmpi-dev installed), "
      "or run one process per part with `sweep --part K/N`");
}
MpiJob::~MpiJob() { g_job = nullptr; }
void MpiJob::AgreeOnCommand(const std::vector<std::string>&) const {}  // one process
void MpiJob::AgreeOnSetup(std::exception_ptr error, std::uint64_t) const {
  if (error) std::rethrow_exception(error);
}
void MpiJob::Abort(int code, const std::string& message) const {
  if (!message.empty()) std::fprintf(stderr, "hrimpact: %s\n", message.c_str());
  std::exit(code);
}
std::uint64_t DistributeSweep(const MpiJob&, IndexRange, const DistOptions&, const ChunkFormatter&,
                              const std::function<void(std::string_view)>&) {
  throw CliExit(4, "sweep: MPI distribution in a build without MPI");
}

#else  // HRIMPACT_WITH_MPI

namespace {

constexpr int kTagRequest = 1, kTagResult = 2, kTagAssign = 3, kTagStop = 4, kTagError = 5;
// Between polls a main thread sleeps this long (or until a local chunk is done): MPI
// messages wait at most this, well below the time of a chunk of the default size.
constexpr auto kPoll = std::chrono::milliseconds(1);
// A RESULT message: chunk number and failed count, then the text.
constexpr std::size_t kResultHead = 2 * sizeof(std::uint64_t);

void SendBytes(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::string RecvBytes(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

// A finished chunk: `bytes` holds the text from `offset` on (a RESULT keeps its head).
struct Done {
  std::uint64_t chunk = 0, failed = 0;
  std::string bytes;
  std::size_t offset = 0;
  std::string_view text() const { return std::string_view(bytes).substr(offset); }
};

// A rank's worker threads: chunk numbers in, finished chunks out.
class LocalPool {
 public:
  LocalPool(int threads, IndexRange range, std::size_t chunk, const ChunkFormatter& format,
            std::size_t head)
      : range_(range), chunk_(chunk), head_(head), format_(format) {
    for (int t = 0; t < threads; ++t) pool_.emplace_back([this, t] { Work(t); });
  }
  ~LocalPool() {
    {
      std::lock_guard lock(mu_);
      closed_ = true;
      queue_.clear();
    }
    work_cv_.notify_all();
    for (auto& t : pool_) t.join();
  }
  void Push(std::uint64_t c) {
    {
      std::lock_guard lock(mu_);
      queue_.push_back(c);
      ++in_flight_;
    }
    work_cv_.notify_one();
  }
  std::size_t InFlight() {
    std::lock_guard lock(mu_);
    return in_flight_;
  }
  // Moves the finished chunks to `out`, waiting up to `wait` for one. Rethrows a
  // worker's exception.
  void Take(std::vector<Done>& out, std::chrono::microseconds wait) {
    std::unique_lock lock(mu_);
    if (done_.empty() && !error_ && wait.count() > 0)
      done_cv_.wait_for(lock, wait, [&] { return !done_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    in_flight_ -= done_.size();
    for (auto& d : done_) out.push_back(std::move(d));
    done_.clear();
  }

 private:
  void Work(int t) {
    while (true) {
      std::uint64_t c;
      {
        std::unique_lock lock(mu_);
        work_cv_.wait(lock, [&] { return closed_ || !queue_.empty(); });
        if (closed_) return;
        c = queue_.front();
        queue_.pop_front();
      }
      Done d;
      d.chunk = c;
      try {
        ChunkText out;
        out.text.assign(head_, '\0');  // room for the RESULT head, filled when sent
        const std::size_t b = range_.begin + c * chunk_;
        format_({b, std::min(range_.end, b + chunk_)}, t, out);
        d.failed = out.failed;
        d.bytes = std::move(out.text);
        d.offset = head_;
      } catch (...) {
        std::lock_guard lock(mu_);
        if (!error_) error_ = std::current_exception();
        done_cv_.notify_all();
        return;
      }
      std::lock_guard lock(mu_);
      done_.push_back(std::move(d));
      done_cv_.notify_all();
    }
  }

  IndexRange range_;
  std::size_t chunk_, head_;
  const ChunkFormatter& format_;
  std::mutex mu_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<std::uint64_t> queue_;
  std::vector<Done> done_;
  std::size_t in_flight_ = 0;
  bool closed_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> pool_;
};

// Worker rank: asks, computes, returns, until STOP and nothing left in flight. Results
// are sent without blocking (a large one waits for rank 0's next poll).
void RunWorkerRank(IndexRange range, const DistOptions& o, const ChunkFormatter& format) {
  LocalPool pool(o.threads, range, o.chunk, format, kResultHead);
  int want = 2 * o.threads;
  MPI_Send(&want, 1, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD);
  bool stopped = false;
  std::vector<Done> done;
  std::deque<std::pair<MPI_Request, std::string> > sending;
  while (!stopped || pool.InFlight() > 0 || !sending.empty()) {
    int flag = 0;
    MPI_Status st;
    bool busy = false;
    while (MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), flag) {
      busy = true;
      std::uint64_t c = 0;
      MPI_Recv(&c, 1, MPI_UINT64_T, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kTagStop)
        stopped = true;
      else
        pool.Push(c);
    }
    while (!sending.empty()) {
      MPI_Test(&sending.front().first, &flag, MPI_STATUS_IGNORE);
      if (!flag) break;
      sending.pop_front();
    }
    try {
      pool.Take(done, busy ? std::chrono::microseconds(0) : kPoll);
    } catch (...) {
      // Rank 0 prints it and ends the job (removing its partial output first).
      const auto [code, message] = ExitOf(std::current_exception());
      std::string bytes(sizeof(int), '\0');
      std::memcpy(bytes.data(), &code, sizeof(int));
      bytes += message;
      SendBytes(bytes, 0, kTagError);
      int never;
      MPI_Recv(&never, 1, MPI_INT, 0, kTagError, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    for (Done& d : done) {
      std::memcpy(d.bytes.data(), &d.chunk, sizeof(std::uint64_t));
      std::memcpy(d.bytes.data() + sizeof(std::uint64_t), &d.failed, sizeof(std::uint64_t));
      auto& [req, bytes] = sending.emplace_back(MPI_REQUEST_NULL, std::move(d.bytes));
      MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagResult,
                MPI_COMM_WORLD, &req);
    }
    done.clear();
  }
}

// Rank 0's bookkeeping: who may get chunks, the reorder window, the writes in order.
struct Coordinator {
  std::uint64_t n_chunks = 0, next_assign = 0, next_emit = 0, failed = 0;
  std::size_t window = 0, pending_bytes = 0, done_rows = 0;
  std::map<std::uint64_t, Done> pending;
  std::vector<int> credits;  // chunks each rank asked for and has not been given
  std::vector<char> asked, stopped;
  int ranks_asked = 0;

  bool CanAssign(std::size_t max_bytes) const {
    return next_assign < n_chunks && next_assign < next_emit + window && pending_bytes < max_bytes;
  }
};

// Receives what the worker ranks sent; false when there was nothing.
bool ReceiveAll(Coordinator& k) {
  bool any = false;
  int flag = 0;
  MPI_Status st;
  while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), flag) {
    any = true;
    const int src = st.MPI_SOURCE;
    std::string bytes = RecvBytes(st);
    if (st.MPI_TAG == kTagRequest) {
      int n = 0;
      std::memcpy(&n, bytes.data(), sizeof(int));
      k.credits[static_cast<std::size_t>(src)] += n;
      k.window += 2 * static_cast<std::size_t>(n);
      k.asked[static_cast<std::size_t>(src)] = 1;
      ++k.ranks_asked;
    } else if (st.MPI_TAG == kTagResult) {
      Done d;
      std::memcpy(&d.chunk, bytes.data(), sizeof(std::uint64_t));
      std::memcpy(&d.failed, bytes.data() + sizeof(std::uint64_t), sizeof(std::uint64_t));
      d.bytes = std::move(bytes);
      d.offset = kResultHead;
      k.pending_bytes += d.bytes.size();
      k.pending.emplace(d.chunk, std::move(d));
      ++k.credits[static_cast<std::size_t>(src)];
    } else if (st.MPI_TAG == kTagError) {
      int code = 4;
      std::memcpy(&code, bytes.data(), sizeof(int));
      throw CliExit(code, fmt::format("rank {}: {}", src, bytes.substr(sizeof(int))));
    }
  }
  return any;
}

std::uint64_t RunRankZero(const MpiJob& job, IndexRange range, const DistOptions& o,
                          const ChunkFormatter& format,
                          const std::function<void(std::string_view)>& write) {
  Coordinator k;
  const std::size_t total = range.end - range.begin;
  k.n_chunks = (total + o.chunk - 1) / o.chunk;
  const auto n = static_cast<std::size_t>(job.size());
  k.credits.assign(n, 0);
  k.asked.assign(n, 0);
  k.stopped.assign(n, 0);
  const std::size_t local_cap = 2 * static_cast<std::size_t>(o.threads);
  k.window = 2 * local_cap;
  LocalPool pool(o.threads, range, o.chunk, format, 0);
  std::vector<Done> local;
  bool busy = true;
  while (k.next_emit < k.n_chunks || k.ranks_asked < job.size() - 1) {
    busy = ReceiveAll(k);
    pool.Take(local, busy ? std::chrono::microseconds(0) : kPoll);
    for (Done& d : local) {
      k.pending_bytes += d.bytes.size();
      k.pending.emplace(d.chunk, std::move(d));
    }
    local.clear();
    for (auto it = k.pending.begin(); it != k.pending.end() && it->first == k.next_emit;
         it = k.pending.erase(it)) {
      write(it->second.text());
      k.failed += it->second.failed;
      k.pending_bytes -= it->second.bytes.size();
      k.done_rows = std::min(total, static_cast<std::size_t>(++k.next_emit) * o.chunk);
      if (o.progress) o.progress(k.done_rows, total);
    }
    while (pool.InFlight() < local_cap && k.CanAssign(o.max_pending_bytes))
      pool.Push(k.next_assign++);
    for (int r = 1; r < job.size(); ++r) {
      int& credit = k.credits[static_cast<std::size_t>(r)];
      for (; credit > 0 && k.CanAssign(o.max_pending_bytes); --credit) {
        const std::uint64_t c = k.next_assign++;
        MPI_Send(&c, 1, MPI_UINT64_T, r, kTagAssign, MPI_COMM_WORLD);
      }
      if (k.next_assign == k.n_chunks && k.asked[static_cast<std::size_t>(r)] &&
          !k.stopped[static_cast<std::size_t>(r)]) {
        const std::uint64_t none = 0;
        MPI_Send(&none, 1, MPI_UINT64_T, r, kTagStop, MPI_COMM_WORLD);
        k.stopped[static_cast<std::size_t>(r)] = 1;
      }
    }
  }
  return k.failed;
}

}  // namespace

MpiJob::MpiJob() {
  g_job = this;
  if (!StartedByLauncher()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
}

MpiJob::~MpiJob() {
  g_job = nullptr;
  if (initialized_) MPI_Finalize();
}

void MpiJob::AgreeOnCommand(const std::vector<std::string>& args) const {
  if (size_ == 1) return;
  const auto [words, shown] = CommandWords(args);
  const std::uint64_t mine = Fingerprint64(words);
  std::uint64_t root = mine;
  MPI_Bcast(&root, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  int differs = mine != root ? rank_ : size_, first = size_;
  MPI_Allreduce(&differs, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first < size_) {
    // The first differing rank's command line, for rank 0's one message.
    std::string theirs = rank_ == first ? shown : "";
    int len = static_cast<int>(theirs.size());
    MPI_Bcast(&len, 1, MPI_INT, first, MPI_COMM_WORLD);
    theirs.resize(static_cast<std::size_t>(len));
    MPI_Bcast(theirs.data(), len, MPI_CHAR, first, MPI_COMM_WORLD);
    if (rank_ != 0) throw CliExit(2, "");
    throw InputError(fmt::format(
        "the ranks do not run the same command: rank {} runs `hrimpact {}`, rank 0 `hrimpact "
        "{}` (every rank must be given the same command and arguments)",
        first, theirs, shown));
  }
  if (args.empty() || args[0] != "sweep") {
    if (rank_ != 0) throw CliExit(2, "");
    throw InputError(fmt::format(
        "`hrimpact {}` started on {} MPI ranks: only `sweep` shares its work over ranks (the "
        "others would run {} times); run it as one process",
        shown, size_, size_));
  }
}

void MpiJob::AgreeOnSetup(std::exception_ptr error, std::uint64_t fingerprint) const {
  if (size_ == 1) {
    if (error) std::rethrow_exception(error);
    return;
  }
  auto [code, message] = error ? ExitOf(error) : std::pair<int, std::string>{0, ""};
  int mine = error ? rank_ : size_, first = size_;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first < size_) {
    // The lowest failing rank's code and message, for everyone (printed by rank 0).
    MPI_Bcast(&code, 1, MPI_INT, first, MPI_COMM_WORLD);
    int len = static_cast<int>(message.size());
    MPI_Bcast(&len, 1, MPI_INT, first, MPI_COMM_WORLD);
    message.resize(static_cast<std::size_t>(len));
    MPI_Bcast(message.data(), len, MPI_CHAR, first, MPI_COMM_WORLD);
    if (rank_ != 0) throw CliExit(code, "");
    throw CliExit(code, first == 0 ? message : fmt::format("rank {}: {}", first, message));
  }
  std::uint64_t lo = 0, hi = 0;
  MPI_Allreduce(&fingerprint, &lo, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&fingerprint, &hi, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  if (lo != hi) {
    if (rank_ != 0) throw CliExit(2, "");
    throw InputError(
        "sweep: the ranks do not run the same sweep (a different command line or input file "
        "on some node; each rank must see the same files)");
  }
}

void MpiJob::Abort(int code, const std::string& message) const {
  if (!message.empty()) std::fprintf(stderr, "hrimpact: %s\n", message.c_str());
  std::fflush(stderr);
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::uint64_t DistributeSweep(const MpiJob& job, IndexRange range, const DistOptions& options,
                              const ChunkFormatter& format,
                              const std::function<void(std::string_view)>& write) {
  DistOptions o = options;
  o.threads = std::max(1, o.threads);
  o.chunk = std::max<std::size_t>(1, o.chunk);
  if (job.rank() != 0) {
    RunWorkerRank(range, o, format);
    return 0;
  }
  return RunRankZero(job, range, o, format, write);
}

#endif  // HRIMPACT_WITH_MPI

}  // namespace hrimpact::cli
