// hrimpact.sweep: the library's threaded sweep driver, rows copied once into numpy columns.
#include "hrimpact/sweep/sweep.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <limits>
#include <thread>

#include "bind.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "motion_args.hpp"

namespace hrimpact::py {

namespace {

// An axis argument as the text `sweep --depth/--set` takes, so that the library parses
// and checks it: "A:B:STEP" / "A:B" / "A" (units allowed), a number, or (lo, hi[, step]).
std::string AxisText(const pb::handle& v) {
  if (v.is_none()) return {};
  if (pb::isinstance<pb::str>(v)) return v.cast<std::string>();
  if (pb::isinstance<pb::tuple>(v) || pb::isinstance<pb::list>(v)) {
    std::string t;
    for (const auto& x : pb::reinterpret_borrow<pb::sequence>(v))
      t += fmt::format("{}{}", t.empty() ? "" : ":", x.cast<double>());
    return t;
  }
  return fmt::format("{}", v.cast<double>());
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
  // depth reached, then in_domain (1 inside the validated domain, 0 outside, NaN for a
  // failed row; the CLI's text "nan", "0", "1").
  std::vector<std::pair<const char*, Column::Kind>> extra;
  if (plan.motion.kind == MotionKind::kReactive)
    extra = {{"t_detect", Column::kDetect}, {"stop_depth", Column::kStopDepth}};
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

// in_domain of a row, as the tool's sweep decides it (RunFlags on the row's scenario).
double InDomain(const SweepPlan& plan, const SweepRow& r) {
  if (r.status != SimStatus::kOk) return std::numeric_limits<double>::quiet_NaN();
  ModelParams params = plan.base;
  Scenario sc;
  std::array<double, kMaxSweepAxes> inputs{};
  plan.PointAt(r.index, params, sc, inputs);
  return (RunFlags(plan.base.kind(), sc, r.metrics) & kRunDomainMask) ? 0.0 : 1.0;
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
        case Column::kInDomain:
          reinterpret_cast<double*>(c.data)[i] = InDomain(plan, r);
          break;
      }
    }
  }
}

// The keyword arguments of sweep(): the motion's axes as given (None: not given).
struct SweepKwargs {
  std::string model;
  pb::object depth, decel;
  std::string motion;
  pb::object speed, detect_force, latency, brake;
  std::string after;
  pb::object retract_speed, params, axes;
  std::string contact;
  double t_end, rtol;
  std::uint64_t random, seed;
  int threads;
  bool raise_on_failure;
};

pb::dict RunSweepPy(const SweepKwargs& k) {
  const ModelKind kind = ModelArg(k.model);
  SweepPlan plan;
  plan.base = ParamsArg(kind, k.params);
  plan.contact = ContactArg(k.contact);
  plan.t_end = k.t_end;
  plan.options.rtol = k.rtol;
  plan.random = k.random;
  plan.seed = k.seed;
  const bool rnd = k.random > 0;
  // The motion's axes through the tool's own rules (what each motion requires and refuses).
  const cli::MotionArgs m = MotionArgTexts(k.motion, k.speed, k.detect_force, k.latency, k.brake,
                                           k.after, k.retract_speed, &AxisText);
  WithKwargNames(
      [&] { cli::AddMotionAxes(m, AxisText(k.depth), AxisText(k.decel), kind, rnd, plan); });
  if (!k.axes.is_none())
    for (const auto& [key, v] : k.axes.cast<pb::dict>()) {
      const std::string name = pb::str(key);
      for (const char* motion_axis :
           {"depth", "decel", "speed", "detect_force", "latency", "brake", "retract_speed"})
        if (name == motion_axis)
          throw InputError(
              fmt::format("axes {}: give the robot's motion as the {} argument", name, name));
      plan.axes.push_back(ParseSweepAxis(name, AxisText(v), kind, rnd, "axes " + name));
    }
  const int threads = k.threads;
  const bool raise_on_failure = k.raise_on_failure;
  if (std::string why = plan.Validate(); !why.empty())
    throw InputError(fmt::format("sweep: {}", why));
  if (threads < 0) throw InputError(fmt::format("threads: must be >= 1 (got {})", threads));
  SweepRunOptions ro;
  ro.threads =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  const std::size_t n = plan.size();
  std::vector<Column> cols = PlanColumns(plan, n);
  std::size_t done = 0, failed = 0, invalid = 0, first_failed = n;
  SimStatus first_status = SimStatus::kOk;
  {
    pb::gil_scoped_release nogil;
    RunSweep(plan, ro, [&](std::span<const SweepRow> rows) {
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
  }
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
  m.def(
      "sweep",
      [](std::string model, pb::object depth, pb::object decel, std::string motion,
         pb::object speed, pb::object detect_force, pb::object latency, pb::object brake,
         std::string after, pb::object retract_speed, pb::object params, pb::object axes,
         std::string contact, double t_end, double rtol, std::uint64_t random, std::uint64_t seed,
         int threads, bool raise_on_failure) {
        return RunSweepPy({std::move(model), std::move(depth), std::move(decel), std::move(motion),
                           std::move(speed), std::move(detect_force), std::move(latency),
                           std::move(brake), std::move(after), std::move(retract_speed),
                           std::move(params), std::move(axes), std::move(contact), t_end, rtol,
                           random, seed, threads, raise_on_failure});
      },
      pb::arg("model"), pb::kw_only(), pb::arg("depth") = pb::none(), pb::arg("decel") = pb::none(),
      pb::arg("motion") = "decel", pb::arg("speed") = pb::none(),
      pb::arg("detect_force") = pb::none(), pb::arg("latency") = pb::none(),
      pb::arg("brake") = pb::none(), pb::arg("after") = "hold",
      pb::arg("retract_speed") = pb::none(), pb::arg("params") = pb::none(),
      pb::arg("axes") = pb::none(), pb::arg("contact") = "bilateral", pb::arg("t_end") = 0.5,
      pb::arg("rtol") = 1e-6, pb::arg("random") = 0, pb::arg("seed") = 1, pb::arg("threads") = 0,
      pb::arg("raise_on_failure") = true,
      R"(Simulates a grid (or Monte Carlo samples) of scenarios, metrics only, on all
cores (`hrimpact sweep`); the GIL is released while it runs.

Each motion input is a range: "A:B:STEP" (units allowed, "5mm:30mm:5mm"), (lo, hi,
step), a single value, or (lo, hi) / "A:B" with random=N.
  motion        "decel": depth [m] and decel [m/s^2] (both required);
                "reactive": speed [m/s], detect_force [N], brake [m/s^2] (required),
                latency [s] (default 0), after "hold" | "retract", retract_speed [m/s]
                (required by after="retract"); arguments of the other motion are refused
  params        values not swept: None, a parameter file path, or a dict name -> value
  axes          further swept parameters: dict name -> range (in the parameter's unit)
  contact       "bilateral" | "unilateral";  t_end [s];  rtol
  random, seed  Monte Carlo: N samples, each input uniform in its range; sample i
                depends on (seed, i) only
  threads       worker threads (0: all cores); the result does not depend on it
  raise_on_failure  False: failed scenarios are returned with their status instead of
                raising SimulationError

Returns a dict column -> numpy array with the columns of the CLI's CSV, one row per
scenario in index order: index (uint64), the axes and the float metrics (float64, SI),
switches/steps/rhs_evals (int64), status (str); reactive adds t_detect [s] (NaN: not
detected) and stop_depth [m]; in_domain is 1.0 inside the models' validated domain, 0.0
outside and NaN for a failed scenario (float64).)");
}

}  // namespace hrimpact::py
