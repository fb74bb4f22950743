// hrimpact.sweep: the library's threaded sweep driver, rows copied once into numpy columns.
#include "hrimpact/sweep/sweep.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "bind.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

// A range argument as a typed axis (nullopt: None): a number (one value), (lo, hi[,
// step]) of numbers or strs with units, each read by `value`, or a str "A:B:STEP" read by
// the library's ParseSweepAxis. Checked by CheckSweepAxis, naming `field`.
template <class Value>
std::optional<SweepAxis> AxisArg(const pb::handle& v, std::string_view name, std::string_view field,
                                 const ModelParams& base, bool random, Value&& value) {
  if (v.is_none()) return std::nullopt;
  if (PyUnicode_Check(v.ptr())) return ParseSweepAxis(name, Str(v, field), base, random, field);
  SweepAxis a;
  a.name = std::string(name);
  if (PyTuple_Check(v.ptr()) || PyList_Check(v.ptr())) {
    const auto seq = pb::reinterpret_borrow<pb::sequence>(v);
    if (seq.size() < 1 || seq.size() > 3)
      WrongType(field, "a value, (lo, hi, step), (lo, hi) or a str \"A:B:STEP\"", v);
    a.lo = value(seq[0], field);
    a.hi = seq.size() >= 2 ? value(seq[1], field) : a.lo;
    a.step = seq.size() == 3 ? value(seq[2], field) : 0.0;
  } else {
    a.lo = a.hi = value(v, field);
  }
  CheckSweepAxis(a, base, random, field);
  return a;
}

// A column of the CSV, filled from a row.
struct Column {
  std::string name;
  enum Kind {
    kIndex,
    kInput,
    kDouble,
    kInt,
    kStatus,
    kDetect,
    kStopDepth,
    kValid,
    kInDomain
  } kind = kIndex;
  std::size_t input = 0;                // kInput: axis position
  double Metrics::*d = nullptr;         // kDouble
  long (*i)(const Metrics&) = nullptr;  // kInt
  pb::array array;
  char* data = nullptr;
};

bool MetricColumn(Column& c) {
  static const std::pair<const char*, double Metrics::*> doubles[] = {
      {"v_init", &Metrics::v_init},
      {"t_imp", &Metrics::t_imp},
      {"peak_force", &Metrics::peak_force},
      {"t_peak_force", &Metrics::t_peak_force},
      {"peak_vel", &Metrics::peak_vel},
      {"max_disp", &Metrics::max_disp},
      {"final_force", &Metrics::final_force},
      {"final_disp", &Metrics::final_disp},
      {"max_rotation", &Metrics::max_rotation}};
  for (const auto& [n, p] : doubles)
    if (c.name == n) {
      c.kind = Column::kDouble;
      c.d = p;
      return true;
    }
  using F = long (*)(const Metrics&);
  static const std::pair<const char*, F> ints[] = {
      {"switches", [](const Metrics& m) { return static_cast<long>(m.switches); }},
      {"steps", [](const Metrics& m) { return m.steps; }},
      {"rhs_evals", [](const Metrics& m) { return m.rhs_evals; }}};
  for (const auto& [n, f] : ints)
    if (c.name == n) {
      c.kind = Column::kInt;
      c.i = f;
      return true;
    }
  return false;
}

// The columns of the CLI's CSV header (model and contact are constants of the call).
std::vector<Column> PlanColumns(const SweepPlan& plan, std::size_t n) {
  std::vector<Column> cols;
  const std::string header = SweepCsvHeader(plan);
  std::size_t a = 0, k = 0;
  while (a < header.size()) {
    const std::size_t b = header.find_first_of(",\n", a);
    Column c;
    c.name = header.substr(a, b - a);
    c.kind = Column::kIndex;
    a = b + 1;
    const std::size_t pos = k++;
    if (c.name == "model" || c.name == "contact") continue;
    if (c.name == "index") {
      c.array = pb::array_t<std::uint64_t>(static_cast<pb::ssize_t>(n));
    } else if (c.name == "status") {
      c.kind = Column::kStatus;
      c.array = pb::array_t<std::uint8_t>(static_cast<pb::ssize_t>(n));
    } else if (pos >= 3 && pos < 3 + plan.axes.size()) {
      c.kind = Column::kInput;
      c.input = pos - 3;
      c.array = pb::array_t<double>(static_cast<pb::ssize_t>(n));
    } else if (MetricColumn(c)) {
      c.array = c.kind == Column::kDouble
                    ? pb::array(pb::array_t<double>(static_cast<pb::ssize_t>(n)))
                    : pb::array(pb::array_t<std::int64_t>(static_cast<pb::ssize_t>(n)));
    } else {
      continue;  // a column this binding does not know is left out, never guessed
    }
    c.data = static_cast<char*>(c.array.mutable_data());
    cols.push_back(std::move(c));
  }
  // The tool's extra columns, in its order: the reactive motion's detection time and
  // depth reached, then valid (1: the run can carry a verdict) and in_domain (1 inside
  // the validated domain), each 0 otherwise and NaN for a failed row (the CLI's text
  // "nan", "0", "1").
  std::vector<std::pair<const char*, Column::Kind>> extra;
  if (plan.motion.kind == MotionKind::kReactive)
    extra = {{"t_detect", Column::kDetect}, {"stop_depth", Column::kStopDepth}};
  extra.emplace_back("valid", Column::kValid);
  extra.emplace_back("in_domain", Column::kInDomain);
  for (const auto& [name, kind] : extra) {
    Column c;
    c.name = name;
    c.kind = kind;
    c.array = pb::array_t<double>(static_cast<pb::ssize_t>(n));
    c.data = static_cast<char*>(c.array.mutable_data());
    cols.push_back(std::move(c));
  }
  return cols;
}

// valid and in_domain of a row, as the tool's sweep decides them (RunFlags on the row's
// scenario, `mask` kRunInvalidMask or kRunDomainMask): 1, 0, or NaN for a failed row.
double RowFlag(const SweepPlan& plan, const SweepRow& r, std::uint32_t mask) {
  if (r.status != SimStatus::kOk) return std::numeric_limits<double>::quiet_NaN();
  ModelParams params = plan.base;
  Scenario sc;
  std::array<double, kMaxSweepAxes> inputs{};
  plan.PointAt(r.index, params, sc, inputs);
  return (RunFlags(plan.base.kind(), sc, r.metrics) & mask) ? 0.0 : 1.0;
}

void Store(const SweepPlan& plan, std::vector<Column>& cols, std::span<const SweepRow> rows,
           std::size_t at) {
  for (Column& c : cols) {
    for (std::size_t j = 0; j < rows.size(); ++j) {
      const SweepRow& r = rows[j];
      const std::size_t i = at + j;
      switch (c.kind) {
        case Column::kIndex:
          reinterpret_cast<std::uint64_t*>(c.data)[i] = r.index;
          break;
        case Column::kInput:
          reinterpret_cast<double*>(c.data)[i] = r.inputs[c.input];
          break;
        case Column::kDouble:
          reinterpret_cast<double*>(c.data)[i] = r.metrics.*c.d;
          break;
        case Column::kInt:
          reinterpret_cast<std::int64_t*>(c.data)[i] = c.i(r.metrics);
          break;
        case Column::kStatus:
          reinterpret_cast<std::uint8_t*>(c.data)[i] = static_cast<std::uint8_t>(r.status);
          break;
        case Column::kDetect:
          reinterpret_cast<double*>(c.data)[i] =
              r.metrics.t_detect.value_or(std::numeric_limits<double>::quiet_NaN());
          break;
        case Column::kStopDepth:
          reinterpret_cast<double*>(c.data)[i] = r.metrics.stop_depth;
          break;
        case Column::kValid:
          reinterpret_cast<double*>(c.data)[i] = RowFlag(plan, r, kRunInvalidMask);
          break;
        case Column::kInDomain:
          reinterpret_cast<double*>(c.data)[i] = RowFlag(plan, r, kRunDomainMask);
          break;
      }
    }
  }
}

// The keyword arguments of sweep() as typed values: the plan and how to run it.
struct SweepKwargs {
  SweepPlan plan;
  int threads = 0;
  bool raise_on_failure = true;
};

constexpr std::string_view kSweepKwargs[] = {
    "depth",      "decel",       "motion",        "speed",  "detect_force", "latency",
    "brake",      "after",       "retract_speed", "params", "axes",         "contact",
    "t_end",      "rtol",        "random",        "seed",   "threads",      "raise_on_failure",
    "robot_mass", "drive_force", "contact_law"};

// A motion input's value: a number in SI or a str with a unit of `q`.
auto QuantityOf(Quantity q) {
  return [q](const pb::handle& v, std::string_view field) { return QuantityArg(v, field, q); };
}

SweepKwargs ParseSweepKwargs(const std::string& model, const pb::kwargs& kw) {
  SweepKwargs k;
  SweepPlan& plan = k.plan;
  const ModelKind kind = ModelArg(model);
  plan.base = ModelParams(kind);
  plan.t_end = 0;  // each row its settled window
  plan.seed = 1;
  // Read first: the ranges are checked for the Monte Carlo (random) or the grid.
  std::optional<pb::object> axes;
  std::map<std::string, pb::object> motion_axes;
  MotionAxes m;
  pb::object params = pb::none();  // read once contact_law is known
  MotionKwargs law;
  for (const auto& [key, value] : kw) {
    const std::string_view name = KeyName(key);
    if (name == "random") {
      const long long n = Int(value, name);
      if (n < 0) throw InputError(fmt::format("random: must be >= 0 (got {})", n));
      plan.random = static_cast<std::uint64_t>(n);
    } else if (name == "seed") {
      const long long n = Int(value, name);
      if (n < 0) throw InputError(fmt::format("seed: must be >= 0 (got {})", n));
      plan.seed = static_cast<std::uint64_t>(n);
    } else if (name == "motion") {
      const std::string text = Str(value, name);
      const auto kindm = ParseMotionKind(text);
      if (!kindm)
        throw InputError(
            fmt::format("motion: unknown motion '{}' (expected decel or reactive)", Shown(text)));
      m.kind = *kindm;
    } else if (name == "after") {
      const std::string text = Str(value, name);
      const auto after = ParseAfterStop(text);
      if (!after)
        throw InputError(
            fmt::format("after: unknown '{}' (expected hold or retract)", Shown(text)));
      m.after = *after;
    } else if (name == "params") {
      params = pb::reinterpret_borrow<pb::object>(value);
    } else if (name == "contact_law") {
      SetMotionKwarg(name, value, law);  // the motion arguments' one reading of it
    } else if (name == "axes") {
      if (!value.is_none()) axes = pb::reinterpret_borrow<pb::object>(value);
    } else if (name == "contact") {
      plan.contact = ContactArg(Str(value, name));
    } else if (name == "t_end") {
      plan.t_end = value.is_none() ? 0.0 : QuantityArg(value, name, Quantity::kTime);
    } else if (name == "rtol") {
      plan.options.rtol = Float(value, name);
    } else if (name == "threads") {
      const long long n = Int(value, name);
      if (n < 0 || n > 4096)
        throw InputError(fmt::format("threads: must be in [0, 4096] (got {})", n));
      k.threads = static_cast<int>(n);
    } else if (name == "raise_on_failure") {
      k.raise_on_failure = Bool(value, name);
    } else if (std::find(std::begin(kSweepKwargs), std::end(kSweepKwargs), name) !=
               std::end(kSweepKwargs)) {
      motion_axes[std::string(name)] = pb::reinterpret_borrow<pb::object>(value);
    } else {
      UnexpectedKwarg("sweep", name, {kSweepKwargs});
    }
  }
  plan.base = ParamsArg(kind, params, law.contact_law);
  if (plan.t_end == 0 && kw.contains("t_end") && !kw["t_end"].is_none())
    throw InputError("t_end: must be a time > 0 s (got 0); None: each row its settled window");
  if (std::string why = ValidateTolerances(plan.options, 0); !why.empty())
    throw InputError(why.rfind("rtol", 0) == 0 ? "rtol: " + why.substr(5) : why);
  const bool random = plan.random > 0;
  // The motion's axes, typed, through the library's rules (what each motion requires and
  // refuses, each range's checks).
  struct MotionAxis {
    const char* name;
    std::optional<SweepAxis> MotionAxes::*field;
    Quantity q;
  };
  static constexpr MotionAxis kAxes[] = {
      {"depth", &MotionAxes::depth, Quantity::kLength},
      {"decel", &MotionAxes::decel, Quantity::kAcceleration},
      {"speed", &MotionAxes::speed, Quantity::kSpeed},
      {"detect_force", &MotionAxes::detect_force, Quantity::kForce},
      {"latency", &MotionAxes::latency, Quantity::kTime},
      {"brake", &MotionAxes::brake, Quantity::kAcceleration},
      {"retract_speed", &MotionAxes::retract_speed, Quantity::kSpeed},
      {"robot_mass", &MotionAxes::robot_mass, Quantity::kMass},
      {"drive_force", &MotionAxes::drive_force, Quantity::kForce}};
  for (const MotionAxis& a : kAxes)
    if (const auto it = motion_axes.find(a.name); it != motion_axes.end())
      m.*a.field = AxisArg(it->second, a.name, a.name, plan.base, random, QuantityOf(a.q));
  AddMotionAxes(m, kind, random, plan);
  if (axes) {
    if (!PyDict_Check(axes->ptr())) WrongType("axes", "a dict name -> range", *axes);
    for (const auto& [key, v] : pb::reinterpret_borrow<pb::dict>(*axes)) {
      const std::string name = Str(key, "axes: a parameter name");
      const std::string field = fmt::format("axes['{}']", Shown(name));
      for (const MotionAxis& a : kAxes)
        if (name == a.name)
          throw InputError(
              fmt::format("{}: give the robot's motion as the {} argument", field, name));
      // A parameter's value: a number in its unit, or a str with a unit.
      const auto value = [&](const pb::handle& x, std::string_view what) {
        if (PyUnicode_Check(x.ptr())) return ParseParamValue(plan.base, name, Str(x, what), what);
        return Float(x, what);
      };
      if (v.is_none()) WrongType(field, "a value, (lo, hi, step), (lo, hi) or a str", v);
      plan.axes.push_back(*AxisArg(v, name, field, plan.base, random, value));
    }
  }
  if (std::string why = plan.Validate(); !why.empty())
    throw InputError(fmt::format("sweep: {}", why));
  return k;
}

// Runs the plan on its threads while this thread, the interpreter's, checks for Ctrl-C
// every 50 ms with the GIL taken back briefly: a KeyboardInterrupt stops the sweep (the
// next block refused) and is raised once every thread has ended.
template <class Sink>
void RunSweepInterruptible(const SweepPlan& plan, const SweepRunOptions& ro, Sink&& sink) {
  struct Cancelled {};
  std::atomic<bool> cancel{false};
  std::exception_ptr error;
  std::mutex mu;
  std::condition_variable cv;
  bool finished = false;
  bool interrupted = false;
  {
    pb::gil_scoped_release nogil;
    std::thread worker([&] {
      try {
        RunSweep(plan, ro, [&](std::span<const SweepRow> rows) {
          if (cancel.load()) throw Cancelled{};
          sink(rows);
        });
      } catch (const Cancelled&) {
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mu);
      finished = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mu);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        pb::gil_scoped_acquire gil;
        interrupted = PyErr_CheckSignals() != 0;  // the exception stays set
      }
      if (interrupted) cancel = true;
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw pb::error_already_set();
  if (error) std::rethrow_exception(error);
}

pb::dict RunSweepPy(const SweepKwargs& k) {
  const SweepPlan& plan = k.plan;
  const int threads = k.threads;
  const bool raise_on_failure = k.raise_on_failure;
  SweepRunOptions ro;
  ro.threads =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  const std::size_t n = plan.size();
  std::vector<Column> cols = PlanColumns(plan, n);
  std::size_t done = 0, failed = 0, invalid = 0, first_failed = n;
  SimStatus first_status = SimStatus::kOk;
  RunSweepInterruptible(plan, ro, [&](std::span<const SweepRow> rows) {
    Store(plan, cols, rows, done);
    for (const SweepRow& r : rows)
      if (r.status != SimStatus::kOk) {
        ++failed;
        invalid += r.status == SimStatus::kInvalidInput;
        if (first_failed == n) {
          first_failed = r.index;
          first_status = r.status;
        }
      }
    done += rows.size();
  });
  if (failed > 0 && raise_on_failure) {
    const std::string what = fmt::format(
        "{} of {} scenarios failed (first: index {}); raise_on_failure=False returns them "
        "with their status",
        failed, n, first_failed);
    if (invalid == failed)
      throw InputError(fmt::format("sweep: invalid parameter values: {}", what));
    RaiseSimulationError(first_status, what);
  }
  pb::dict out;
  pb::list status_names;
  for (int s = 0; s <= static_cast<int>(SimStatus::kInvalidInput); ++s)
    status_names.append(std::string(SimStatusName(static_cast<SimStatus>(s))));
  const pb::object names = pb::module_::import("numpy").attr("array")(status_names);
  for (Column& c : cols)
    out[pb::str(c.name)] = c.kind == Column::kStatus ? names[c.array] : pb::object(c.array);
  return out;
}

}  // namespace

void RegisterSweep(pb::module_& m) {
  pb::options sig;
  sig.disable_function_signatures();
  m.def(
      "sweep",
      [](const std::string& model, const pb::kwargs& kw) {
        return RunSweepPy(ParseSweepKwargs(model, kw));
      },
      pb::arg("model"),
      "sweep(model, *, depth=None, decel=None, motion='decel', speed=None, detect_force=None, "
      "latency=None, brake=None, after='hold', retract_speed=None, params=None, axes=None, "
      "contact='bilateral', t_end=None, rtol=1e-6, random=0, seed=1, threads=0, "
      "raise_on_failure=True, robot_mass=None, drive_force=None, contact_law=None) -> dict\n\n"
      R"(Simulates a grid (or Monte Carlo samples) of scenarios, metrics only, on all
cores (`hrimpact sweep`); the GIL is released while it runs, and Ctrl-C stops it
(KeyboardInterrupt) within a fraction of a second.

Each motion input is a range: "A:B:STEP" (units allowed, "5mm:30mm:5mm"), (lo, hi,
step), a single value, or (lo, hi) / "A:B" with random=N.
  motion        "decel": depth [m] and decel [m/s^2] (both required);
                "reactive": speed [m/s], detect_force [N], brake [m/s^2] (required),
                latency [s] (default 0), after "hold" | "retract", retract_speed [m/s]
  robot_mass    either motion: the robot effective mass m_R [kg] (a range or a value;
                None: prescribed); drive_force [N] with it (default 0)
  contact_law   "kelvin-voigt" | "hunt-crossley" (not a range); None: the params' 
                (required by after="retract"); arguments of the other motion are refused
  params        values not swept: None, a parameter file path, or a dict name -> value
  axes          further swept parameters: dict name -> range (in the parameter's unit)
  contact       "bilateral" | "unilateral";  rtol
  t_end         [s] for every row; None (default): each row its settled window (the
                robot's stop + 0.5 s), as the CLI's sweep
  random, seed  Monte Carlo: N samples, each input uniform in its range; sample i
                depends on (seed, i) only
  threads       worker threads (0: all cores); the result does not depend on it
  raise_on_failure  False: failed scenarios are returned with their status instead of
                raising SimulationError

Returns a dict column -> numpy array with the columns of the CLI's CSV, one row per
scenario in index order: index (uint64), the axes and the float metrics (float64, SI),
switches/steps/rhs_evals (int64), status (str); reactive adds t_detect [s] (NaN: not
detected) and stop_depth [m]; valid is 1.0 when the run can carry a verdict (not
truncated, the geometry kept), in_domain 1.0 inside the models' validated domain, each
0.0 otherwise and NaN for a failed scenario (float64).)");
}

}  // namespace hrimpact::py
