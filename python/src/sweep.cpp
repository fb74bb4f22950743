// hrimpact.sweep: the library's threaded sweep driver, rows copied once into numpy columns.
#include "hrimpact/sweep/sweep.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <thread>

#include "bind.hpp"
#include "hrimpact/core/error.hpp"

namespace hrimpact::py {

namespace {

// An axis argument as the text `sweep --depth/--set` takes, so that the library parses
// and checks it: "A:B:STEP" / "A:B" / "A" (units allowed), a number, or (lo, hi[, step]).
std::string AxisText(const pb::handle& v) {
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
  enum Kind { kIndex, kInput, kDouble, kInt, kStatus } kind = kIndex;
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
  return cols;
}

void Store(std::vector<Column>& cols, std::span<const SweepRow> rows, std::size_t at) {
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
      }
    }
  }
}

pb::dict RunSweepPy(const std::string& model, const pb::object& depth, const pb::object& decel,
                    const pb::object& params, const pb::object& axes, const std::string& contact,
                    double t_end, double rtol, std::uint64_t random, std::uint64_t seed,
                    int threads, bool raise_on_failure) {
  const ModelKind kind = ModelArg(model);
  SweepPlan plan;
  plan.base = ParamsArg(kind, params);
  plan.contact = ContactArg(contact);
  plan.t_end = t_end;
  plan.options.rtol = rtol;
  plan.random = random;
  plan.seed = seed;
  const bool rnd = random > 0;
  plan.axes.push_back(ParseSweepAxis("depth", AxisText(depth), kind, rnd, "depth"));
  plan.axes.push_back(ParseSweepAxis("decel", AxisText(decel), kind, rnd, "decel"));
  if (!axes.is_none())
    for (const auto& [k, v] : axes.cast<pb::dict>()) {
      const std::string name = pb::str(k);
      if (name == "depth" || name == "decel")
        throw InputError(
            fmt::format("axes {}: give the robot's motion as the {} argument", name, name));
      plan.axes.push_back(ParseSweepAxis(name, AxisText(v), kind, rnd, "axes " + name));
    }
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
      Store(cols, rows, done);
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
  m.def("sweep", &RunSweepPy, pb::arg("model"), pb::kw_only(), pb::arg("depth"), pb::arg("decel"),
        pb::arg("params") = pb::none(), pb::arg("axes") = pb::none(),
        pb::arg("contact") = "bilateral", pb::arg("t_end") = 0.5, pb::arg("rtol") = 1e-6,
        pb::arg("random") = 0, pb::arg("seed") = 1, pb::arg("threads") = 0,
        pb::arg("raise_on_failure") = true,
        R"(Simulates a grid (or Monte Carlo samples) of scenarios, metrics only, on all
cores (`hrimpact sweep`); the GIL is released while it runs.

  depth, decel  ranges: "A:B:STEP" (units allowed, "5mm:30mm:5mm"), (lo, hi, step),
                a single value, or (lo, hi) / "A:B" with random=N
  params        values not swept: None, a parameter file path, or a dict name -> value
  axes          further swept parameters: dict name -> range (in the parameter's unit)
  contact       "bilateral" | "unilateral";  t_end [s];  rtol
  random, seed  Monte Carlo: N samples, each input uniform in its range; sample i
                depends on (seed, i) only
  threads       worker threads (0: all cores); the result does not depend on it
  raise_on_failure  False: failed scenarios are returned with their status instead of
                raising SimulationError

Returns a dict column -> numpy array with the columns of the CLI's CSV (index uint64,
the axes and float metrics float64 in SI units, switches/steps/rhs_evals int64, status
str), one row per scenario in index order.)");
}

}  // namespace hrimpact::py
