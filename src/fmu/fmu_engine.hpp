// The model behind one FMU instance: a real-time session of the configured model and
// motion, advanced from communication point to communication point (private header;
// the FMI 2.0 functions in src/fmi/ hold no physics and call only this).
#pragma once

#include <memory>
#include <span>
#include <string>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/fmu/fmu.hpp"

namespace hrimpact::fmu {

/// The FMU's output values at the current communication point.
struct Outputs {
  double force = 0, render_force = 0, x = 0, disp = 0, vel = 0;
  double phi1 = 0, omega1 = 0, phi2 = 0, omega2 = 0;
  double peak_force = 0;  ///< largest force since the start [N]
  double max_disp = 0;    ///< largest disp since the start [m]
  double s = 0;           ///< robot position [m]
  int mode1 = 0, mode2 = 0;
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

  /// The dynamic state (session, outputs) is plain bytes: it is saved and restored by
  /// copying StateSize() bytes, which also serializes it.
  static std::size_t StateSize();
  void SaveState(unsigned char* out) const;
  /// Returns "" on success, else why the bytes are no state of this engine (unchanged).
  std::string RestoreState(const unsigned char* in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Outputs out_;
  bool failed_ = false;
};

}  // namespace hrimpact::fmu
