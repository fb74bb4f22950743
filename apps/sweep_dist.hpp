// Running a sweep's scenarios over MPI ranks (docs/cluster.md).
//
// The layer knows nothing of models or columns: it hands out chunks of a range of
// scenario indices, each rank turns a chunk into its text (one line per index, the same
// text whichever rank or thread makes it), and rank 0 writes the chunks in index order.
// So the file is byte-identical to the single-process one for any number of ranks,
// threads and any chunk size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hrimpact/sweep/sweep.hpp"

namespace hrimpact::cli {

/// The text of a chunk of scenarios and how many of them failed (status != ok).
struct ChunkText {
  std::string text;
  std::uint64_t failed = 0;
};

/// Appends the lines of the scenarios `range` to `out.text` (in index order), called
/// concurrently from the rank's worker threads; `thread` in [0, threads) names the
/// caller's scratch space.
using ChunkFormatter = std::function<void(IndexRange range, int thread, ChunkText& out)>;

struct DistOptions {
  int threads = 1;          ///< worker threads per rank (>= 1)
  std::size_t chunk = 256;  ///< scenarios per work unit
  /// Rank 0 hands out a chunk only while at most this many bytes of finished chunks
  /// wait for an earlier one (the reorder window's memory bound).
  std::size_t max_pending_bytes = std::size_t{256} << 20;
  /// Rank 0: called after each chunk is written (scenarios done, total).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// The MPI job this process belongs to, made once by main() before the command line is
/// read (every command joins it, so that no rank waits for one that runs something
/// else). Without MPI support, or when not started by an MPI launcher, the process is
/// rank 0 of 1.
class MpiJob {
 public:
  /// Initializes MPI when the process was started by mpirun/srun. Throws InputError
  /// when it was started for several ranks by a build without MPI.
  MpiJob();
  ~MpiJob();  ///< finalizes MPI
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;
  /// The job main() made (std::logic_error before that).
  static const MpiJob& Current();

  /// Collective, before any work: `args` (argv[1..]) must be the same on every rank but
  /// for --threads (a rank's share of its node), and with several ranks the command
  /// must be `sweep`, the one that shares its work. Otherwise every rank throws: rank 0
  /// InputError naming the first rank that differs and both command lines, the others
  /// CliExit(2) silently.
  void AgreeOnCommand(const std::vector<std::string>& args) const;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks of this job on this node (to share its cores between them).
  int local_size() const { return local_size_; }

  /// Collective. `error` is this rank's failure while setting up (or null). When any
  /// rank failed, every rank throws: rank 0 the lowest failing rank's message and exit
  /// code (InputError: 2), the others the same code silently. Then, when
  /// `fingerprint`s differ between ranks (a different command or input file on some
  /// node), every rank throws InputError (rank 0 with the message).
  void AgreeOnSetup(std::exception_ptr error, std::uint64_t fingerprint) const;
  /// Prints `message` (unless empty) and ends every rank of the job with `code`.
  [[noreturn]] void Abort(int code, const std::string& message) const;

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool initialized_ = false;
};

/// True in the processes an MPI launcher started as rank 1, 2, ...: they leave the
/// messages about the (same) command line to rank 0, so a job prints each once.
bool IsSecondaryRank();

/// The exit code and message main() gives an exception (InputError: 2, CliExit: its
/// code, anything else: 4, "internal error: ...").
std::pair<int, std::string> ExitOf(const std::exception_ptr& error);

/// Collective over the job (size() > 1): runs `range` in chunks handed out on demand
/// to every rank's `threads` workers. On rank 0, `write` receives the chunks' text in
/// index order and the number of failed scenarios is returned; other ranks return 0.
/// A worker's exception ends the job (Abort) after rank 0 has dropped its output:
/// rank 0 rethrows it as CliExit.
std::uint64_t DistributeSweep(const MpiJob& job, IndexRange range, const DistOptions& options,
                              const ChunkFormatter& format,
                              const std::function<void(std::string_view)>& write);

}  // namespace hrimpact::cli
