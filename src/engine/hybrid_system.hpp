// What the hybrid driver (hybrid.hpp) asks of a model in one hybrid mode, as code: the
// witness table (Drake-style named witness functions), the monitor table (the observables
// whose extrema it tracks) and the HybridSystem concept (private header).
//
// A system declares its witnesses once, in order, as a table of {name, crossing, reset}:
//
//   enum class PmlaReset : std::uint8_t { kMotionBreak, kElbow, kContact, kDetect };
//   static constexpr std::array<WitnessSpec<PmlaReset>, 4> kWitnesses{{
//       {"motion_break", Crossing::kPositiveThenNonPositive, PmlaReset::kMotionBreak}, ...}};
//
// Witnesses(t, x, g) fills g[k] for row k; the driver locates the crossing of each row and
// hands the row's reset to Apply(reset, ...), which selects the reset map by that enum.
// CheckWitnessTable() (part of the concept) makes the table and the enum agree:
// every row has a distinct non-empty name and a reset whose value is its row.
//
// Monitors are declared the same way, a table of {name, track}:
//
//   static constexpr std::array<MonitorSpec, 4> kMonitors{{
//       {"force", Track::kMax}, {"disp", Track::kMax}, {"vel", Track::kMaxMin},
//       {"rotation", Track::kMaxAtPoints}}};
//
// Probe() and Observe() fill each row's value and rate; the driver tracks every row the
// same way and hands the system a MonitorSummary at the end (Finish), from which the
// system fills its metrics.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// How the driver tracks a monitor, an observable whose extrema the metrics need: its
/// largest value, or its largest and smallest, over the continuous solution (at every
/// step end and event, and inside a step at a root of the monitor's rate located on the
/// dense output). kMaxAtPoints: a monitor without a rate, at step ends and events only.
/// kAtMaxOf: not an extremum of its own but the row's value where row `of` attains its
/// maximum (e.g. the robot's speed at the peak force); its summary's max holds that value
/// and time.
enum class Track : std::uint8_t { kMax, kMaxMin, kMaxAtPoints, kAtMaxOf };

/// One monitor row of a system's table: its name (messages, tests), how it is tracked and,
/// for kAtMaxOf, the row whose maximum it is read at.
struct MonitorSpec {
  std::string_view name;
  Track track;
  std::size_t of = 0;
};

/// A monitor's value and its time derivative at a point (rate 0 for kMaxAtPoints).
struct Monitor {
  double value = 0, rate = 0;
};
template <std::size_t M>
using MonitorValues = std::array<Monitor, M>;

/// The largest value offered and its time.
struct ExtremumTracker {
  double value = -std::numeric_limits<double>::infinity();
  double time = 0;
  void Offer(double t, double q) {
    if (q > value) {
      value = q;
      time = t;
    }
  }
};

/// What the driver tracked of a system's monitors over a run, for the system's metrics:
/// each row's maximum, the maximum of its negative (kMaxMin rows), its value at the end
/// (as last computed) and its value and rate there re-evaluated in the final modes.
template <std::size_t M>
struct MonitorSummary {
  std::array<ExtremumTracker, M> max{}, neg_max{};
  MonitorValues<M> end{}, end_fresh{};
};

/// A witness row that equals a monitor in the current mode (e.g. the unilateral contact's
/// witness is the force while pushing): a dip of it below zero and back within one step
/// shows as an interior minimum of the monitor. {-1, -1}: none in this mode.
struct WitnessMonitor {
  int witness = -1, monitor = -1;
};

/// True when the monitor table is well formed: names non-empty and distinct.
template <std::size_t M>
constexpr bool CheckMonitorTable(const std::array<MonitorSpec, M>& table) {
  for (std::size_t k = 0; k < M; ++k) {
    if (table[k].name.empty()) return false;
    for (std::size_t j = 0; j < k; ++j)
      if (table[j].name == table[k].name) return false;
    if (table[k].track == Track::kAtMaxOf &&
        (table[k].of >= M || table[table[k].of].track == Track::kAtMaxOf))
      return false;
  }
  return true;
}

/// The crossing that triggers a witness's event (Drake's WitnessFunctionDirection).
/// Every witness here is positive while its mode holds, so the driver locates only the
/// crossing from g > 0 to g <= 0; a witness that is inactive in the current mode reads +1.
enum class Crossing : std::uint8_t { kPositiveThenNonPositive };

/// One witness function: its name (messages, tests), the crossing it triggers on and the
/// reset map its event applies.
template <class ResetT>
struct WitnessSpec {
  std::string_view name;
  Crossing crossing;
  ResetT reset;
};

/// The first K rows of a table (a system with optional trailing witnesses, e.g. the
/// detection of a reactive motion, declares them last and takes the prefix it needs).
template <std::size_t K, class ResetT, std::size_t M>
constexpr std::array<WitnessSpec<ResetT>, K> WitnessPrefix(
    const std::array<WitnessSpec<ResetT>, M>& table) {
  static_assert(K <= M);
  std::array<WitnessSpec<ResetT>, K> out{};
  for (std::size_t k = 0; k < K; ++k) out[k] = table[k];
  return out;
}

/// The row of `reset` in `table` (a compile-time index into the witness array).
template <class ResetT, std::size_t K>
constexpr int WitnessIndex(const std::array<WitnessSpec<ResetT>, K>& table, ResetT reset) {
  for (std::size_t k = 0; k < K; ++k)
    if (table[k].reset == reset) return static_cast<int>(k);
  return -1;
}

/// True when the table is well formed for the driver: names non-empty and distinct,
/// every reset equal to its row (so a reset and its witness are one fact, and distinct),
/// every crossing one the driver locates.
template <class ResetT, std::size_t K>
constexpr bool CheckWitnessTable(const std::array<WitnessSpec<ResetT>, K>& table) {
  for (std::size_t k = 0; k < K; ++k) {
    if (table[k].name.empty()) return false;
    if (static_cast<std::size_t>(table[k].reset) != k) return false;
    if (table[k].crossing != Crossing::kPositiveThenNonPositive) return false;
    for (std::size_t j = 0; j < k; ++j)
      if (table[j].name == table[k].name) return false;
  }
  return K > 0;
}

/// The contract of a model in one hybrid mode, as the driver uses it.
///   State: std::array<double, N>; Reset: the enum of its reset maps; kWitnesses: the table;
///   kMonitors: the monitor table.
///   operator()(x, dxdt, t): the smooth RHS of the mode (counts rhs_evals).
///   Witnesses(t, x, g) / Probe(t, x, dxdt, g, mon): the witnesses (and the monitors,
///     sharing the kinematics); g[k] > 0: no event.
///   Apply(reset, t, x, events): the reset map; returns the mode switches it made (0 for
///     a profile knot). InitModes(t, x, events): consistent modes at t (start, restarts:
///     zero-length motion pieces, a detection already reached); the switches made.
///   StartModes(t, x): the modes of a start at rest at t.
///   Observe, MakeSample: the monitors and an output sample at a point.
///   Stationary(): nothing changes any more.
///   WitnessAsMonitor(): the witness row equal to a monitor in this mode, or {-1, -1}.
///   Finish(t, x, summary, metrics): the system's metrics from the run's monitors.
template <class S>
concept HybridSystem = requires(S& s, const S& cs, const typename S::State& x,
                                typename S::State& xm, typename S::State& dx, double t,
                                std::array<double, S::kWitnesses.size()>& g,
                                MonitorValues<S::kMonitors.size()>& mon,
                                const MonitorSummary<S::kMonitors.size()>& sum, Metrics& m,
                                std::vector<Event>& events) {
  typename S::Reset;
  requires std::is_enum_v<typename S::Reset>;
  requires std::same_as<typename S::State,
                        std::array<double, std::tuple_size_v<typename S::State>>>;
  requires std::same_as<std::remove_cvref_t<decltype(S::kWitnesses)>,
                        std::array<WitnessSpec<typename S::Reset>, S::kWitnesses.size()>>;
  requires CheckWitnessTable(S::kWitnesses);
  requires std::same_as<std::remove_cvref_t<decltype(S::kMonitors)>,
                        std::array<MonitorSpec, S::kMonitors.size()>>;
  requires CheckMonitorTable(S::kMonitors);
  cs(x, dx, t);
  cs.Witnesses(t, x, g);
  cs.Probe(t, x, dx, g, mon);
  { s.Apply(S::kWitnesses[0].reset, t, xm, events) } -> std::same_as<int>;
  { s.InitModes(t, xm, events) } -> std::same_as<int>;
  s.StartModes(t, x);
  { cs.Observe(t, x, dx) } -> std::same_as<MonitorValues<S::kMonitors.size()>>;
  { cs.MakeSample(t, x) } -> std::same_as<Sample>;
  { cs.Stationary() } -> std::same_as<bool>;
  { cs.WitnessAsMonitor() } -> std::same_as<WitnessMonitor>;
  { cs.rhs_evals } -> std::convertible_to<long>;
  cs.Finish(t, x, sum, m);
};

/// The monitors at (t, x) with the derivative re-evaluated in the system's current modes
/// (at t_end: e.g. whether the force still rises); the extra right-hand side is not
/// counted as work of the integrator.
template <HybridSystem System>
MonitorValues<System::kMonitors.size()> FreshMonitorsAt(const System& sys, double t,
                                                        const typename System::State& x) {
  typename System::State dxdt{};
  const long evals = sys.rhs_evals;
  sys(x, dxdt, t);
  sys.rhs_evals = evals;
  return sys.Observe(t, x, dxdt);
}

/// The persistent part of a run: everything a later AdvanceTo() starts from.
template <class State, std::size_t M>
struct HybridCore {
  State x{};
  double t = 0;
  double dt_guess = 0;
  long steps = 0;
  int switches = 0;
  std::array<ExtremumTracker, M> max{}, neg_max{};  // each monitor's max and max of -value
  MonitorValues<M> o_last{};
  bool o_last_valid = false;
};

}  // namespace hrimpact::detail
