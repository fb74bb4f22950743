// The model behind one FMU instance: a real-time session of the configured model and
// motion, advanced from communication point to communication point, with the run
// checks of a run ending there (private header; the FMI 2.0 functions in src/fmi/ hold
// no physics and call only this).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact::fmu {

class StateWriter;
class StateReader;

/// The FMU's output values at the current communication point. Before the first step
/// they are those at the start: a built-in motion's at contact (peak_force = force,
/// max_disp = 0), a driven FMU's at rest (all 0) until its first sample. Always finite.
struct Outputs {
  double force = 0, render_force = 0, x = 0, disp = 0, vel = 0;
  double phi1 = 0, omega1 = 0, phi2 = 0, omega2 = 0;
  double peak_force = 0;  ///< largest force since the start [N]
  double max_disp = 0;    ///< largest disp since the start [m]
  double s = 0;           ///< robot position [m]
  double v = 0;           ///< built-in motion: robot speed s' [m/s] (a body's own, §11)
  double t_detect = -1;   ///< reactive detection time since contact [s]; -1 before it
  double t_stop = -1;     ///< built-in robot's stop time since contact [s]; -1 before it
  int mode1 = 0, mode2 = 0;
  FmuRunStatus status = FmuRunStatus::kOk;
};

class Engine {
 public:
  /// Builds the session at rest (t = 0 is the instant of contact for a built-in motion).
  /// Throws InputError when the configuration is invalid.
  explicit Engine(const FmuConfig& config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Driven motion: one tick with the robot at `s` [m] moving at `v` [m/s] at time `t`
  /// [s] (the first tick defines the start; then the motion between the last two ticks
  /// is docs/model.md §10's cubic Hermite). Built-in motion: integrates to `t` (s, v
  /// unused). Returns "" on success, otherwise the reason (the state is then unchanged
  /// for a refused tick, or undefined after a numerical failure: see `failed()`).
  std::string Advance(double t, double s, double v);

  /// True after a numerical failure (the instance can only be reset or rolled back).
  bool failed() const { return failed_; }
  const Outputs& outputs() const { return out_; }
  /// Events located by the last Advance(), in time order.
  std::span<const Event> last_events() const;
  /// The time reached: since contact (built-in motions), the latest sample's (driven;
  /// NaN before the first) [s].
  double time() const;

  /// The library's run checks (CheckRun) of a run ending at the current point. A driven
  /// FMU does not know its robot's plan: only the arm's checks apply there (geometry,
  /// joint rotation, a still rising force).
  const RunChecks& checks() const { return checks_; }
  /// One line for each run check that fails and was not reported since the start
  /// ("outside the validated domain: ..." or "no verdict: ..."): with at_end false only
  /// those that going on cannot undo (geometry, rotation, contact speed, deceleration,
  /// a depth beyond the validated range), with at_end true every one (a truncated
  /// window too). Each is reported once.
  std::vector<std::string> TakeWarnings(bool at_end);

  /// The dynamic part of an FMU state (fmu_state.hpp): built-in motions the time
  /// reached (the outputs are simulated again from it), driven ones the session's
  /// snapshot and the outputs; the run checks reported.
  void Save(StateWriter& w) const;
  /// Reads it back, checked; "" on success, else why (the engine is then unusable).
  std::string Restore(StateReader& r);

 private:
  void Check(const Metrics& m, double t_end);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  Outputs out_;
  bool failed_ = false;
  RunChecks checks_;
  std::uint32_t sticky_ = 0;  ///< flags of checks_ that going on cannot undo
  std::uint32_t warned_ = 0;  ///< flags reported by TakeWarnings
};

}  // namespace hrimpact::fmu
