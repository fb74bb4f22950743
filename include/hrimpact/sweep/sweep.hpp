// Parameter sweeps: a cartesian grid or Monte Carlo samples of scenarios and
// parameters, each simulated (metrics only) into one row.
//
// The core is engine-neutral: a SweepPlan maps an index in [0, size()) to one scenario
// (deterministically, whatever runs it), and RunChunk(plan, range) simulates a range of
// indices into rows. RunSweep() is the threaded driver on top; the CLI's MPI driver
// (docs/cluster.md) hands chunks to ranks the same way, and PartRange() splits the
// indices for job arrays: a row's text depends on its index only, so every way of
// running a plan writes the same bytes.
//
//   hrimpact::SweepPlan plan;
//   plan.base = hrimpact::ModelParams(hrimpact::ModelKind::kPmla);
//   plan.axes = {{"depth", 0.005, 0.03, 0.005}, {"decel", 1, 5, 1}, {"Kr", 4000, 6000, 500}};
//   std::vector<hrimpact::SweepRow> rows;
//   hrimpact::SimData ws;
//   hrimpact::RunChunk(plan, {0, plan.size()}, ws, rows);
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// At most this many swept inputs (depth, decel and every parameter of either model).
inline constexpr std::size_t kMaxSweepAxes = 16;

/// One swept input: "depth" [m], "decel" [m/s^2] or a parameter name of the model
/// (in its unit, see ModelParams::Info()).
struct SweepAxis {
  std::string name;
  double lo = 0;    ///< first grid value / lower bound of the random range
  double hi = 0;    ///< last grid value (within step/1e9) / upper bound
  double step = 0;  ///< grid spacing > 0; 0: the single value lo (grid), ignored (random)

  /// Number of grid values: floor((hi - lo) / step) + 1, or 1 when step is 0.
  std::size_t Count() const;
  /// The i-th grid value lo + i step (the last one snapped to hi when within rounding).
  double GridValue(std::size_t i) const;
};

/// Everything a sweep needs; the index -> scenario map is a pure function of it.
struct SweepPlan {
  ModelParams base{};  ///< the model and the values of the parameters not swept
  Contact contact = Contact::kBilateral;
  /// The robot's motion; its kind says what may be swept. decel: the axes depth and
  /// decel (both required). reactive: speed [m/s], detect_force [N], latency [s], brake
  /// [m/s^2] and retract_speed [m/s], each optional (not swept: this motion's value).
  RobotMotion motion{};
  /// End time [s]; 0 (the default): each row its settled window, SettledEndTime of its
  /// motion (include/hrimpact/core/request.hpp), the window every front-end defaults to.
  double t_end = 0;
  /// Integration options; samples are never stored (metrics only).
  SimOptions options = [] {
    SimOptions o;
    o.rtol = 1e-6;
    o.sampling = Sampling::None();
    return o;
  }();
  /// The swept inputs, in column order: normally depth, decel, then parameters.
  /// Depth and decel must be present (their values define the robot's motion).
  std::vector<SweepAxis> axes;
  /// > 0: Monte Carlo with this many samples, each input uniform in [lo, hi]; the
  /// sample's random numbers derive from (seed, index) only. 0: the cartesian grid,
  /// row-major (the last axis varies fastest).
  std::uint64_t random = 0;
  std::uint64_t seed = 0;

  /// Number of scenarios.
  std::size_t size() const;
  /// Checks the axes (names known and distinct, depth and decel present, ranges
  /// ordered, at most kMaxSweepAxes, size <= 1e10). Empty when valid, else a reason.
  std::string Validate() const;
  /// The scenario of `index` (< size()): its parameters, scenario and axis values.
  void PointAt(std::size_t index, ModelParams& params, Scenario& scenario,
               std::array<double, kMaxSweepAxes>& inputs) const;
};

/// The result of one scenario. Trivially copyable (can be sent as bytes).
struct SweepRow {
  std::uint64_t index = 0;  ///< scenario index in the plan
  SimStatus status = SimStatus::kOk;
  std::array<double, kMaxSweepAxes> inputs{};  ///< values of plan.axes, in order
  Metrics metrics{};
};

/// Half-open range of scenario indices [begin, end).
struct IndexRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The `k`-th (1-based) of `n` near-equal consecutive parts of [0, total): parts
/// 1..n cover it exactly once, in order (a job array's task k computes this part).
IndexRange PartRange(std::size_t total, std::size_t k, std::size_t n);

/// Simulates the plan's scenarios `range` in index order, appending one row each to
/// `rows`, four at a time in lanes (SimulateBatch, its results kept in `ws`). Does not
/// allocate per scenario once `ws` has grown, beyond `rows`' growth (reserve it). The plan
/// must be valid (Validate()); invalid parameter values give rows with kInvalidInput.
void RunChunk(const SweepPlan& plan, IndexRange range, SimData& ws, std::vector<SweepRow>& rows);
/// Convenience: the rows of `range` with a fresh SimData.
std::vector<SweepRow> RunChunk(const SweepPlan& plan, IndexRange range);

/// An extra CSV column computed from a row (e.g. a later `--region R` pass/fail).
struct SweepColumn {
  std::string name;
  /// Appends the field's text for `row` (no separator) to `out`.
  std::function<void(const SweepPlan& plan, const SweepRow& row, std::string& out)> append;
};

/// CSV header: index, model, contact, the axes' names, v_init, t_imp, peak_force,
/// t_peak_force, peak_vel, max_disp, final_force, final_disp, max_rotation, switches,
/// steps, rhs_evals, status, then the extra columns. SI units.
std::string SweepCsvHeader(const SweepPlan& plan, std::span<const SweepColumn> extra = {});
/// Appends the rows' CSV lines (numbers in shortest round-trip form) to `out`.
void AppendSweepCsv(const SweepPlan& plan, std::span<const SweepRow> rows, std::string& out,
                    std::span<const SweepColumn> extra = {});

/// Options of the threaded driver.
struct SweepRunOptions {
  int threads = 1;          ///< worker threads (>= 1)
  std::size_t chunk = 256;  ///< scenarios per work unit
  /// Only these scenarios (clipped to the plan's; default all), e.g. a PartRange().
  IndexRange range{0, static_cast<std::size_t>(-1)};
  /// Called (under the driver's lock) after each block is emitted: rows done, total.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// Runs the plan (options.range of it) on `threads` threads. `sink` receives consecutive
/// blocks of rows in index order, one call at a time (never concurrently), whatever the
/// thread count:
/// the output is identical for any `threads`. Exceptions thrown by `sink` stop the
/// sweep and are rethrown.
void RunSweep(const SweepPlan& plan, const SweepRunOptions& options,
              const std::function<void(std::span<const SweepRow>)>& sink);

/// As RunSweep, with each block first turned into text by `format` on the thread that
/// simulated it (concurrently, outside the driver's lock; e.g. AppendSweepCsv), then
/// handed with its text to `write` in index order, one call at a time. Formatting a row
/// costs a fifth of simulating it: done under the lock it capped 2 threads at 1.7x.
void RunSweepFormatted(
    const SweepPlan& plan, const SweepRunOptions& options,
    const std::function<void(std::span<const SweepRow>, std::string&)>& format,
    const std::function<void(std::span<const SweepRow>, std::string_view)>& write);

/// A sweep's peak force over its depth x deceleration grid: the typed result a report
/// draws as a heat map. Where the sweep has other inputs (parameters, Monte Carlo points
/// sharing a grid value), a cell holds the largest peak force over them.
///
///   const hrimpact::SweepResult map = hrimpact::SweepResultFromRows(plan, rows);
///   double f = map.PeakForce(0, 0);  // at depths[0], decels[0]
struct SweepResult {
  std::string model;               ///< "pmla" / "human" (empty: not known)
  std::vector<double> depths;      ///< stop depths [m], ascending, distinct
  std::vector<double> decels;      ///< decelerations [m/s^2], ascending, distinct
  std::vector<double> peak_force;  ///< [N], [i_decel * depths.size() + i_depth]; NaN: no point
  double PeakForce(std::size_t i_depth, std::size_t i_decel) const {
    return peak_force[i_decel * depths.size() + i_depth];
  }
};

/// The grid of scattered points (depth [m], deceleration [m/s^2], peak force [N]; equal
/// lengths): values within 1e-9 (relative) of each other are one grid value.
SweepResult SweepResultFromPoints(std::span<const double> depth, std::span<const double> decel,
                                  std::span<const double> peak_force);
/// The grid of a plan's rows (a failed row counts as no point).
SweepResult SweepResultFromRows(const SweepPlan& plan, std::span<const SweepRow> rows);

/// Parses a sweep range for axis `name` of `kind`'s model: "A:B:STEP" (grid), "A:B"
/// (random only) or "A" (a single value); values may carry the unit suffix (depth and
/// lengths: 5mm, 2cm, 0.02m). Throws InputError naming `flag`.
SweepAxis ParseSweepAxis(std::string_view name, std::string_view text, ModelKind kind, bool random,
                         std::string_view flag);
/// The same for the parameters of `base` (its tissue law's: Kh, n, lambda for
/// Hunt–Crossley, docs/model.md §12).
SweepAxis ParseSweepAxis(std::string_view name, std::string_view text, const ModelParams& base,
                         bool random, std::string_view flag);

/// Checks a typed axis for `kind`'s model as ParseSweepAxis checks a text: a known input
/// (depth, decel, a reactive input or a parameter), finite, lo <= hi, a grid range with a
/// step > 0 (lo == hi: a single value, step 0), a Monte Carlo range without one, values
/// in the input's domain (> 0; >= 0 for the latency and the parameters that allow it).
/// Throws InputError naming `field`.
void CheckSweepAxis(const SweepAxis& axis, ModelKind kind, bool random, std::string_view field);
/// The same for the parameters of `base` (its tissue law's).
void CheckSweepAxis(const SweepAxis& axis, const ModelParams& base, bool random,
                    std::string_view field);

/// The robot's motion of a sweep as requested: its kind and each input's range (nullopt:
/// not given; SweepAxis::name is set from the field).
struct MotionAxes {
  MotionKind kind = MotionKind::kDecel;
  AfterStop after = AfterStop::kHold;
  std::optional<SweepAxis> depth, decel;  ///< decel: both required
  /// reactive: speed, detect_force and brake required, latency optional (0),
  /// retract_speed required by after retract (and refused otherwise)
  std::optional<SweepAxis> speed, detect_force, latency, brake, retract_speed;
  /// either motion (optional): the robot's body, docs/model.md §11 (not given: prescribed)
  std::optional<SweepAxis> robot_mass, drive_force;
};

/// Sets plan.motion and appends the motion's axes (depth, decel | speed, detect_force,
/// latency, brake, retract_speed) to plan.axes, checked as a request's fields: the
/// motion's kind sweepable (not profile), an input of the other motion refused
/// ("brake: not used by motion decel"), a required one refused when missing
/// ("speed: required by motion reactive"), each axis by CheckSweepAxis, and decel's four
/// corners by ValidateDepthDecel (its contact speed and stop time are monotonic in depth
/// and deceleration), the robot body's ends by WithRobotBody (request.hpp). Throws
/// InputError naming the field.
void AddMotionAxes(const MotionAxes& motion, ModelKind kind, bool random, SweepPlan& plan);

}  // namespace hrimpact
