// Sweeps: index -> scenario map, RunChunk, CSV rows, the threaded driver.
#include "hrimpact/sweep/sweep.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <thread>

#include "hrimpact/core/request.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

// SplitMix64 finalizer: a bijective 64-bit mix with good avalanche.
std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) for (seed, index, axis): a counter-based generator, so a sample's
// numbers depend on nothing else (thread count, chunking, order of evaluation).
double Uniform01(std::uint64_t seed, std::uint64_t index, std::size_t axis) {
  const std::uint64_t key = Mix64(Mix64(seed) ^ (index * 0xD1B54A32D192ED03ull));
  const std::uint64_t r = Mix64(key + static_cast<std::uint64_t>(axis) * 0x9E3779B97F4A7C15ull);
  return static_cast<double>(r >> 11) * 0x1.0p-53;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where an axis goes: the robot's depth, its deceleration, or a parameter index.
constexpr int kDepth = -1, kDecel = -2, kUnknown = -3;
// ... or a parameter of the reactive motion.
constexpr int kSpeed = -4, kDetectForce = -5, kLatency = -6, kBrake = -7, kRetractSpeed = -8;
// ... or the robot's body (docs/model.md §11), of either motion.
constexpr int kRobotMass = -9, kDriveForce = -10;
bool ReactiveOnly(int target) { return target <= kSpeed && target >= kRetractSpeed; }
int AxisTarget(const ModelParams& base, std::string_view name) {
  if (name == "robot_mass") return kRobotMass;
  if (name == "drive_force") return kDriveForce;
  if (name == "speed") return kSpeed;
  if (name == "detect_force") return kDetectForce;
  if (name == "latency") return kLatency;
  if (name == "brake") return kBrake;
  if (name == "retract_speed") return kRetractSpeed;
  if (name == "depth") return kDepth;
  if (name == "decel") return kDecel;
  const int i = base.IndexOf(name);
  return i >= 0 ? i : kUnknown;
}

// Whether an axis value is in its input's domain: the latency and a parameter that may
// be zero >= 0, every other input > 0 (the one rule of ParseSweepAxis and CheckSweepAxis).
enum ValueProblem { kValueOk, kValueNegative, kValueNotPositive };
ValueProblem AxisValueProblem(const ModelParams& probe, int target, double v) {
  const bool zero_ok = target == kLatency || target == kDriveForce ||
                       (target >= 0 && probe.Info()[static_cast<std::size_t>(target)].allow_zero);
  if (zero_ok) return std::isfinite(v) && v >= 0 ? kValueOk : kValueNegative;
  return std::isfinite(v) && v > 0 ? kValueOk : kValueNotPositive;
}

}  // namespace

std::size_t SweepAxis::Count() const {
  if (!(step > 0)) return 1;
  return static_cast<std::size_t>(std::floor((hi - lo) / step + 1e-9)) + 1;
}

double SweepAxis::GridValue(std::size_t i) const {
  const double v = lo + static_cast<double>(i) * step;
  return std::abs(v - hi) <= 1e-9 * step ? hi : v;
}

std::size_t SweepPlan::size() const {
  if (random > 0) return static_cast<std::size_t>(random);
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.Count();
  return n;
}

std::string SweepPlan::Validate() const {
  if (axes.size() > kMaxSweepAxes)
    return fmt::format("at most {} swept inputs (got {})", kMaxSweepAxes, axes.size());
  bool depth = false, decel = false;
  const SweepAxis *mass = nullptr, *drive = nullptr;
  const bool reactive = motion.kind == MotionKind::kReactive;
  if (motion.kind == MotionKind::kProfile) return "a profile motion has no parameters to sweep";
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const SweepAxis& a = axes[i];
    const int target = AxisTarget(base, a.name);
    if (target == kUnknown)
      return fmt::format("unknown swept input '{}' (depth, decel or a {} parameter)", a.name,
                         ModelName(base.kind()));
    if (reactive && (target == kDepth || target == kDecel))
      return fmt::format("'{}' is not an input of the reactive motion", a.name);
    if (!reactive && ReactiveOnly(target))
      return fmt::format("'{}' is an input of the reactive motion only", a.name);
    depth |= target == kDepth;
    decel |= target == kDecel;
    if (target == kRobotMass) mass = &a;
    if (target == kDriveForce) drive = &a;
    for (std::size_t j = 0; j < i; ++j)
      if (axes[j].name == a.name) return fmt::format("'{}' is swept twice", a.name);
    if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || !std::isfinite(a.step))
      return fmt::format("{}: range must be finite", a.name);
    if (a.hi < a.lo)
      return fmt::format("{}: range end {} is below its start {}", a.name, a.hi, a.lo);
    if (a.step < 0) return fmt::format("{}: step must be > 0 (got {})", a.name, a.step);
    if (random == 0 && a.step == 0 && a.hi != a.lo)
      return fmt::format("{}: a grid range needs a step (A:B:STEP)", a.name);
  }
  // The robot's body at its axes' ends, checked as a request's (a finite mass refused
  // with a retract, a drive force without a mass, the mass's range).
  if (mass || drive)
    for (double m : {mass ? mass->lo : kInf, mass ? mass->hi : kInf})
      for (double f : {drive ? drive->lo : 0.0, drive ? drive->hi : 0.0}) try {
          WithRobotBody(motion, m, f);
        } catch (const InputError& e) {
          return e.what();
        }
  if (!reactive && !depth) return "the depth must be given (a value or a range)";
  if (!reactive && !decel) return "the deceleration must be given (a value or a range)";
  if (random == 0) {
    double n = 1;
    for (const auto& a : axes) n *= static_cast<double>(a.Count());
    if (n > 1e10) return fmt::format("the grid has {:.3g} scenarios (at most 1e10)", n);
  } else if (random > 10'000'000'000ull) {
    return fmt::format("random: {} samples are too many (at most 1e10)", random);
  }
  if (!(std::isfinite(t_end) && t_end >= 0 && t_end <= kMaxEndTime))
    return fmt::format("t_end: must be in (0, {:g}] s, or 0 for each row's settled window (got {})",
                       kMaxEndTime, t_end);
  return {};
}

void SweepPlan::PointAt(std::size_t index, ModelParams& params, Scenario& scenario,
                        std::array<double, kMaxSweepAxes>& inputs) const {
  params = base;
  scenario = Scenario{};
  scenario.robot = motion;
  scenario.contact = contact;
  scenario.t_end = t_end;
  // Grid: row-major digits of the index, the last axis fastest.
  std::size_t rest = index;
  for (std::size_t k = axes.size(); k-- > 0;) {
    const SweepAxis& a = axes[k];
    double v;
    if (random > 0) {
      v = a.lo + (a.hi - a.lo) * Uniform01(seed, index, k);
    } else {
      const std::size_t n = a.Count();
      v = a.GridValue(rest % n);
      rest /= n;
    }
    inputs[k] = v;
    const int target = AxisTarget(base, a.name);
    ReactiveParams& r = scenario.robot.reactive;
    if (target == kDepth)
      scenario.robot.depth = v;
    else if (target == kDecel)
      scenario.robot.decel = v;
    else if (target == kSpeed)
      r.speed = v;
    else if (target == kDetectForce)
      r.detect_force = v;
    else if (target == kLatency)
      r.latency = v;
    else if (target == kBrake)
      r.brake = v;
    else if (target == kRetractSpeed)
      r.retract_speed = v;
    else if (target == kRobotMass)
      scenario.robot.robot_mass = v;
    else if (target == kDriveForce)
      scenario.robot.drive_force = v;
    else if (target >= 0)
      params.Set(static_cast<std::size_t>(target), v);
  }
  for (std::size_t k = axes.size(); k < kMaxSweepAxes; ++k) inputs[k] = 0;
  // No window given: the row's own settled window, as every front-end's default.
  if (!(t_end > 0)) scenario.t_end = SettledEndTime(scenario.robot);
}

IndexRange PartRange(std::size_t total, std::size_t k, std::size_t n) {
  // total * k / n without overflow (total <= 1e10, n <= total): split in quotient and rest.
  auto edge = [&](std::size_t i) { return (total / n) * i + (total % n) * i / n; };
  return {edge(k - 1), edge(k)};
}

namespace {

bool SameParams(const ModelParams& a, const ModelParams& b) {
  if (a.kind() != b.kind() || a.contact_law() != b.contact_law()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.Get(i) != b.Get(i)) return false;
  return true;
}

}  // namespace

void RunChunk(const SweepPlan& plan, IndexRange range, SimData& ws, std::vector<SweepRow>& rows) {
  SimOptions opt = plan.options;
  opt.sampling = Sampling::None();
  ModelParams params;
  Scenario sc;
  // The model is compiled once per distinct parameter set: once for the chunk when no
  // axis sweeps a parameter, else when the parameters change from the previous point.
  std::optional<Model> model;
  // Rows of one model are simulated in blocks (SimulateBatch: several at a time), their
  // results kept in the thread's SimData with their buffers (no allocation per row).
  constexpr std::size_t kBlock = 64;
  std::array<Scenario, kBlock> block;
  if (ws.batch.size() < kBlock) ws.batch.resize(kBlock);
  const std::span<SimResult> results(ws.batch.data(), kBlock);
  std::size_t n = 0, first = 0;  // the block's size and its first row in `rows`
  auto flush = [&] {
    SimulateBatch(*model, std::span(block.data(), n), opt, results.first(n));
    for (std::size_t k = 0; k < n; ++k) {
      rows[first + k].status = results[k].status;
      rows[first + k].metrics = results[k].metrics;
    }
    n = 0;
  };
  for (std::size_t i = range.begin; i < range.end; ++i) {
    SweepRow row;
    row.index = i;
    plan.PointAt(i, params, sc, row.inputs);
    if (!model || !SameParams(model->params(), params)) {
      if (n > 0) flush();
      model.reset();
      try {
        model.emplace(params);
      } catch (const InputError&) {
      }
    }
    if (!model) {  // rejected parameters: the overload that makes them a status
      const SimResult& res = Simulate(params, sc, opt, ws);
      row.status = res.status;
      row.metrics = res.metrics;
      rows.push_back(row);
      continue;
    }
    if (n == 0) first = rows.size();
    rows.push_back(row);
    block[n++] = sc;
    if (n == kBlock) flush();
  }
  if (n > 0) flush();
}

std::vector<SweepRow> RunChunk(const SweepPlan& plan, IndexRange range) {
  std::vector<SweepRow> rows;
  rows.reserve(range.end > range.begin ? range.end - range.begin : 0);
  SimData ws;
  RunChunk(plan, range, ws, rows);
  return rows;
}

std::string SweepCsvHeader(const SweepPlan& plan, std::span<const SweepColumn> extra) {
  std::string h = "index,model,contact";
  for (const auto& a : plan.axes) h += "," + a.name;
  h += ",v_init,t_imp,peak_force,t_peak_force,peak_vel,max_disp,final_force,final_disp,"
       "max_rotation,switches,steps,rhs_evals,status";
  for (const auto& c : extra) h += "," + c.name;
  h += '\n';
  return h;
}

void AppendSweepCsv(const SweepPlan& plan, std::span<const SweepRow> rows, std::string& out,
                    std::span<const SweepColumn> extra) {
  const std::string_view model = ModelName(plan.base.kind());
  const std::string_view contact = ContactName(plan.contact);
  auto it = std::back_inserter(out);
  for (const SweepRow& r : rows) {
    fmt::format_to(it, FMT_COMPILE("{},{},{}"), r.index, model, contact);
    for (std::size_t k = 0; k < plan.axes.size(); ++k)
      fmt::format_to(it, FMT_COMPILE(",{}"), r.inputs[k]);
    const Metrics& m = r.metrics;
    fmt::format_to(it, FMT_COMPILE(",{},{},{},{},{},{},{},{},{},{},{},{},{}"), m.v_init, m.t_imp,
                   m.peak_force, m.t_peak_force, m.peak_vel, m.max_disp, m.final_force,
                   m.final_disp, m.max_rotation, m.switches, m.steps, m.rhs_evals,
                   SimStatusName(r.status));
    for (const auto& c : extra) {
      out += ',';
      c.append(plan, r, out);
    }
    out += '\n';
  }
}

void RunSweepFormatted(
    const SweepPlan& plan, const SweepRunOptions& options,
    const std::function<void(std::span<const SweepRow>, std::string&)>& format,
    const std::function<void(std::span<const SweepRow>, std::string_view)>& write) {
  const std::size_t first = std::min(options.range.begin, plan.size());
  const std::size_t last = std::clamp(options.range.end, first, plan.size());
  const std::size_t total = last - first;
  const std::size_t chunk = std::max<std::size_t>(1, options.chunk);
  const std::size_t n_chunks = (total + chunk - 1) / chunk;
  const int threads = static_cast<int>(
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, options.threads)), 1,
                              std::max<std::size_t>(1, n_chunks)));
  // Work units are handed out in order; finished ones wait in `pending` until all
  // earlier ones have been written. A worker never runs more than `window` units ahead
  // of the emission point (bounded memory). Simulating and formatting happen outside
  // the lock; only the in-order writes are serialized.
  struct Block {
    std::vector<SweepRow> rows;
    std::string text;
  };
  const std::size_t window = 4 * static_cast<std::size_t>(threads);
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::condition_variable cv;
  std::size_t next_emit = 0, done = 0;
  std::map<std::size_t, Block> pending;
  std::vector<Block> spare;  // emitted blocks whose buffers are reused
  std::exception_ptr error;
  std::atomic<bool> stop{false};

  auto worker = [&] {
    SimData ws;
    Block b;
    while (!stop.load()) {
      const std::size_t c = next.fetch_add(1);
      if (c >= n_chunks) break;
      {
        std::unique_lock lock(mu);
        cv.wait(lock, [&] { return stop.load() || c < next_emit + window; });
        if (stop.load()) break;
        if (!spare.empty()) {  // b is empty here: reuse an emitted block's buffers
          b = std::move(spare.back());
          spare.pop_back();
        }
      }
      b.rows.clear();
      b.rows.reserve(chunk);
      b.text.clear();
      const IndexRange r{first + c * chunk, first + std::min(total, (c + 1) * chunk)};
      try {
        RunChunk(plan, r, ws, b.rows);
        if (format) format(b.rows, b.text);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
        stop.store(true);
        cv.notify_all();
        break;
      }
      std::lock_guard lock(mu);
      pending.emplace(c, std::move(b));
      b = {};
      try {
        // After a failure (stop) nothing more is written.
        for (auto it = pending.find(next_emit); !stop.load() && it != pending.end();
             it = pending.find(next_emit)) {
          write(it->second.rows, it->second.text);
          done += it->second.rows.size();
          spare.push_back(std::move(it->second));
          pending.erase(it);
          ++next_emit;
          if (options.progress) options.progress(done, total);
        }
      } catch (...) {
        if (!error) error = std::current_exception();
        stop.store(true);
      }
      cv.notify_all();
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void RunSweep(const SweepPlan& plan, const SweepRunOptions& options,
              const std::function<void(std::span<const SweepRow>)>& sink) {
  RunSweepFormatted(plan, options, nullptr,
                    [&](std::span<const SweepRow> rows, std::string_view) { sink(rows); });
}

SweepAxis ParseSweepAxis(std::string_view name, std::string_view text, ModelKind kind, bool random,
                         std::string_view flag) {
  return ParseSweepAxis(name, text, ModelParams(kind), random, flag);
}

SweepAxis ParseSweepAxis(std::string_view name, std::string_view text, const ModelParams& probe,
                         bool random, std::string_view flag) {
  const ModelKind kind = probe.kind();
  const int target = AxisTarget(probe, name);
  if (target == kUnknown) {
    std::string known;
    for (const auto& i : probe.Info()) known += (known.empty() ? "" : ", ") + std::string(i.name);
    throw InputError(fmt::format("{}: unknown {} parameter '{}' (expected one of {})", flag,
                                 ModelName(kind), name, known));
  }
  // Split at ':' into 1, 2 or 3 parts.
  std::vector<std::string_view> parts;
  std::size_t pos = 0;
  while (true) {
    const std::size_t c = text.find(':', pos);
    parts.push_back(
        text.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos));
    if (c == std::string_view::npos) break;
    pos = c + 1;
  }
  const std::string what(flag);
  if (parts.size() > 3)
    throw InputError(
        fmt::format("{}: '{}' is not a range (expected A:B:STEP, A:B or A)", flag, text));
  auto value = [&](std::string_view s) {
    if (target == kDepth) return ParseLength(s, what);
    if (target == kDecel) return ParseNumber(s, what, "m/s^2");
    if (target == kBrake) return ParseQuantity(s, Quantity::kAcceleration, what);
    if (target == kSpeed || target == kRetractSpeed)
      return ParseQuantity(s, Quantity::kSpeed, what);
    if (target == kDetectForce || target == kDriveForce)
      return ParseQuantity(s, Quantity::kForce, what);
    if (target == kRobotMass) return ParseQuantity(s, Quantity::kMass, what);
    if (target == kLatency) return ParseQuantity(s, Quantity::kTime, what);
    const ParamInfo& info = probe.Info()[static_cast<std::size_t>(target)];
    return info.unit == "m" ? ParseLength(s, what) : ParseNumber(s, what, info.unit);
  };
  SweepAxis a;
  a.name = std::string(name);
  a.lo = value(parts[0]);
  a.hi = parts.size() >= 2 ? value(parts[1]) : a.lo;
  if (parts.size() == 3) {
    if (random)
      throw InputError(fmt::format(
          "{}: '{}': with --random give a range A:B (sampled uniformly), not a step", flag, text));
    a.step = value(parts[2]);
    if (!(a.step > 0))
      throw InputError(fmt::format("{}: step must be > 0 (got '{}')", flag, parts[2]));
  } else if (parts.size() == 2 && !random) {
    throw InputError(
        fmt::format("{}: '{}': a grid range needs a step, A:B:STEP (or --random N)", flag, text));
  }
  if (a.hi < a.lo)
    throw InputError(
        fmt::format("{}: '{}': the end {} is below the start {}", flag, text, a.hi, a.lo));
  if (a.step > 0 && (a.hi - a.lo) / a.step > 1e9)
    throw InputError(fmt::format("{}: '{}' has more than 1e9 values", flag, text));
  // The values must be valid for the model (> 0, or >= 0 where allowed).
  for (double v : {a.lo, a.hi}) {
    const ValueProblem p = AxisValueProblem(probe, target, v);
    if (p == kValueOk) continue;
    const char* rel = p == kValueNegative ? ">=" : ">";
    if (target < 0)  // depth, decel and the reactive motion's inputs
      throw InputError(fmt::format("{}: '{}': values must be {} 0", flag, text, rel));
    throw InputError(fmt::format("{}: '{}': {} must be {} 0 (got {})", flag, text, name, rel, v));
  }
  return a;
}

void CheckSweepAxis(const SweepAxis& a, ModelKind kind, bool random, std::string_view field) {
  CheckSweepAxis(a, ModelParams(kind), random, field);
}

void CheckSweepAxis(const SweepAxis& a, const ModelParams& probe, bool random,
                    std::string_view field) {
  const ModelKind kind = probe.kind();
  const int target = AxisTarget(probe, a.name);
  if (target == kUnknown) {
    std::string known;
    for (const auto& i : probe.Info()) known += (known.empty() ? "" : ", ") + std::string(i.name);
    throw InputError(fmt::format("{}: unknown {} parameter '{}' (expected one of {})", field,
                                 ModelName(kind), a.name, known));
  }
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || !std::isfinite(a.step))
    throw InputError(
        fmt::format("{}: the range must be finite (got {}, {}, {})", field, a.lo, a.hi, a.step));
  if (a.hi < a.lo)
    throw InputError(fmt::format("{}: the end {} is below the start {}", field, a.hi, a.lo));
  if (random && a.step != 0)
    throw InputError(fmt::format(
        "{}: a Monte Carlo range is (lo, hi), sampled uniformly, without a step", field));
  if (!random && a.step < 0)
    throw InputError(fmt::format("{}: the step must be > 0 (got {})", field, a.step));
  if (!random && a.step == 0 && a.hi != a.lo)
    throw InputError(fmt::format("{}: a grid range needs a step, (lo, hi, step)", field));
  if (a.step > 0 && (a.hi - a.lo) / a.step > 1e9)
    throw InputError(fmt::format("{}: the range has more than 1e9 values", field));
  for (double v : {a.lo, a.hi})
    if (const ValueProblem p = AxisValueProblem(probe, target, v); p != kValueOk)
      throw InputError(fmt::format("{}: values must be {} 0 (got {})", field,
                                   p == kValueNegative ? ">=" : ">", v));
}

}  // namespace hrimpact
