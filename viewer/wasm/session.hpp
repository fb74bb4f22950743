// Drive mode's real-time session (hrimpact::RealtimeSession, docs/model.md §10): one per
// page, driven by the ticks the page sends; every force the gauge shows is the session's.
#pragma once

#include <emscripten/val.h>

#include <cstddef>
#include <string>

namespace hrimpact::wasm {

/// {model, params: {NAME: value}, contact, haptic_scale, force_max} -> {"model", "contact",
/// "haptic_scale", "force_max"} as accepted; replaces the current session. Throws
/// InputError naming the field (call through the guard).
std::string SessionStart(const std::string& config);

/// One driven tick: the robot at (t, s, v) -> the tick as JSON {t, s, force, render_force,
/// peak_force, x, disp, vel, phi1, omega1, phi2, omega2, steps, n_events, status}.
std::string SessionStep(double t, double s, double v);

/// Ticks (t, s, v) x n in one Float64Array, stepped in order; stops at the first tick not
/// "ok"/"first" -> {count (ticks stepped), max_render_force (over them), peak_force (the
/// session's since its start), last (the last tick, as SessionStep)}.
std::string SessionTicks(const emscripten::val& knots);

/// The ticks SessionTicksBuffered() steps at most in one call.
inline constexpr std::size_t kKnotBufferTicks = 4096;

/// The knot buffer in the module's memory (3 * kKnotBufferTicks doubles): the page writes
/// a frame's ticks there and calls SessionTicksBuffered, with no array conversion.
emscripten::val KnotBuffer();

/// SessionTicks on the first `n` ticks of the knot buffer.
std::string SessionTicksBuffered(int n);

/// Back to rest, before the first tick (same configuration).
void SessionReset();

/// Knots (t, s, v) x n as the profile CSV `hrimpact simulate --motion profile` reads
/// (header t,s,v; each number in the shortest form that reads back to the same double).
std::string ProfileCsv(const emscripten::val& knots);

}  // namespace hrimpact::wasm
