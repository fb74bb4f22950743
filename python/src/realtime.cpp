// hrimpact.RealtimeSession: the library's real-time session (docs/model.md §10) driven tick
// by tick from Python. A tick's outcome is its status, as in C++: a late or non-finite
// tick is refused with the state unchanged, nothing is raised.
#include "hrimpact/core/realtime.hpp"

#include <fmt/format.h>

#include <cstring>
#include <limits>
#include <string>

#include "bind.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

struct PySession {
  ModelKind kind;
  bool has_motion;
  RealtimeSession session;
};

constexpr std::string_view kSessionOwn[] = {"params",    "contact", "haptic_scale",
                                            "force_max", "rtol",    "max_steps_per_tick"};

std::unique_ptr<PySession> MakeSession(const std::string& model, const pb::kwargs& kw) {
  const ModelKind kind = ModelArg(model);
  RealtimeConfig cfg;
  pb::object params = pb::none();  // read once contact_law is known
  MotionKwargs motion;             // the built-in motion of advance_to(), as simulate() takes it
  for (const auto& [key, value] : kw) {
    const std::string_view name = KeyName(key);
    if (name == "params")
      params = pb::reinterpret_borrow<pb::object>(value);
    else if (name == "contact")
      cfg.contact = ContactArg(Str(value, name));
    else if (name == "haptic_scale")
      cfg.haptic_scale = Float(value, name);
    else if (name == "force_max")
      cfg.force_max = value.is_none() ? std::numeric_limits<double>::infinity()
                                      : QuantityArg(value, name, Quantity::kForce);
    else if (name == "rtol")
      cfg.options.rtol = Float(value, name);
    else if (name == "max_steps_per_tick")
      cfg.max_steps_per_tick = static_cast<long>(Int(value, name));
    else if (!SetMotionKwarg(name, value, motion))
      UnexpectedKwarg("RealtimeSession", name, {kSessionOwn, kMotionKwargs});
  }
  cfg.params = ParamsArg(kind, params, motion.contact_law);
  if (motion.field_given && !motion.motion_given)
    throw InputError(
        "motion: the built-in motion's arguments need motion= (decel, reactive "
        "or profile)");
  if (motion.motion_given) cfg.motion = ResolveMotion(motion.spec.motion);
  return std::make_unique<PySession>(PySession{kind, motion.motion_given, RealtimeSession(cfg)});
}

pb::list TickEvents(const TickResult& r) {
  pb::list out;
  for (std::size_t i = 0; i < r.n_events; ++i) {
    pb::dict e;
    e["t"] = r.events[i].t;
    e["kind"] = std::string(EventKindName(r.events[i].kind));
    e["joint"] = r.events[i].joint;
    out.append(std::move(e));
  }
  return out;
}

constexpr std::size_t kStateBytes = sizeof(std::uint64_t) + SessionState::kBytes;

// hrimpact.Tick: the TickResult of a step, read-only.
void RegisterTick(pb::module_& m) {
  using T = TickResult;
  static constexpr Field<T, double> kDoubles[] = {
      {"t", &T::t, "t_k [s] (a refused tick: the latest accepted tick's)"},
      {"s", &T::s, "robot position [m]"},
      {"force", &T::force, "contact force F(t_k) [N]"},
      {"render_force", &T::render_force,
       "min(force_max, max(0, haptic_scale F(t_k))) [N]: what a device renders"},
      {"peak_force", &T::peak_force, "max F inside the tick, located on the dense output [N]"},
      {"x", &T::x, "tissue compression [m]"},
      {"disp", &T::disp, "displacement of the impact point [m]"},
      {"vel", &T::vel, "its velocity [m/s]"},
      {"phi1", &T::phi1, "PMLA: elbow; human: shoulder angle [rad]"},
      {"omega1", &T::omega1, "[rad/s]"},
      {"phi2", &T::phi2, "human: elbow angle [rad] (PMLA: 0)"},
      {"omega2", &T::omega2, "[rad/s]"}};
  pb::class_<T> tick(
      m, "Tick",
      "The result of one tick of a RealtimeSession (docs/model.md §10), at the tick's "
      "time unless said otherwise. PMLA: phi1/omega1/mode1 are the elbow's.");
  DefFields(tick, kDoubles)
      .def_readonly("mode1", &T::mode1, "0 stick, +1/-1 slip direction")
      .def_readonly("mode2", &T::mode2, "human elbow's mode")
      .def_readonly("steps", &T::steps,
                    "integration steps taken in the tick (they add up to the run's)")
      .def_readonly("events_truncated", &T::events_truncated,
                    "more events than a tick holds (16): the rest were dropped")
      .def_property_readonly("events", &TickEvents,
                             "list of {'t' [s], 'kind', 'joint'}: the events inside the tick")
      .def_property_readonly(
          "status", [](const T& r) { return std::string(TickStatusName(r.status)); },
          "'ok', 'first' (defines t_0, nothing integrated); refused with the state unchanged "
          "and the latest accepted tick's figures: 'late' (t less than 1 us after the "
          "previous tick), 'non_finite', 'out_of_range' (|t| > 1e10 s, |s| > 1 m, |v| > 10 "
          "m/s, or a moving tick longer than the step budget spans), 'bad_start' (bilateral "
          "contact must start at s = 0), 'wrong_mode', 'over_budget' (the step budget ran "
          "out), 'failed' (numerical failure, see sim_status)")
      .def_property_readonly(
          "sim_status", [](const T& r) { return std::string(SimStatusName(r.sim_status)); },
          "the integrator's status when status is 'failed' (else 'ok')")
      .def("__repr__", [](const T& r) {
        return fmt::format("<hrimpact.Tick {} t={:.6g} s force={:.6g} N render_force={:.6g} N>",
                           TickStatusName(r.status), r.t, r.force, r.render_force);
      });
}

}  // namespace

void RegisterRealtime(pb::module_& m) {
  RegisterTick(m);
  pb::class_<PySession>(
      m, "RealtimeSession",
      R"(RealtimeSession(model, *, params=None, contact='bilateral', haptic_scale=1.0,
                force_max=None, rtol=1e-8, max_steps_per_tick=2000, motion=None, ...)

One impact model driven tick by tick (docs/model.md §10; `hrimpact rt`), for VR, haptics
and co-simulation. Not thread-safe: one per thread.
  model         "pmla" | "human"
  params        None (defaults), a parameter file path, or a dict name -> value
  contact       "bilateral" (the first tick at s = 0) | "unilateral" (may start at s < 0)
  haptic_scale  kappa in (0, 1]: render_force = min(force_max, max(0, kappa F)) [-]
  force_max     the device's force limit F_max [N] (or "20N"); None: no limit
  rtol          relative tolerance of the integrator
  max_steps_per_tick  step budget of one call (beyond it: status 'over_budget')
  motion, depth, decel, speed, detect_force, latency, brake, after, retract_speed,
  profile       the built-in motion of advance_to(), as simulate() takes it (None:
                step() only)
Raises InputError naming the argument when the configuration is invalid.)")
      .def(pb::init([](const std::string& model, const pb::kwargs& kw) {
             return MakeSession(model, kw);
           }),
           pb::arg("model"))
      .def(
          "step",
          [](PySession& p, double t, double s, double v) {
            pb::gil_scoped_release nogil;
            return p.session.Step(t, s, v);
          },
          pb::arg("t"), pb::arg("s"), pb::arg("v"),
          "Driven tick: the robot at time t [s], position s [m], speed v [m/s]. Over the tick "
          "the motion is the cubic Hermite through the two latest ticks; the first tick "
          "defines t_0 (status 'first'). Returns a Tick; a refused tick says why in its "
          "status and leaves the state unchanged.")
      .def(
          "advance_to",
          [](PySession& p, double t) {
            if (!p.has_motion)
              throw InputError(
                  "advance_to: the session has no built-in motion (give motion= to "
                  "RealtimeSession)");
            pb::gil_scoped_release nogil;
            return p.session.AdvanceTo(t);
          },
          pb::arg("t"),
          "Built-in motion: advances it from t = 0 (or the current time) to t [s], its events "
          "located inside; the state equals simulate()'s at t. advance_to(0): the state at "
          "contact.")
      .def(
          "reset", [](PySession& p) { p.session.Reset(); }, "Back to rest, before the first tick.")
      .def_property_readonly(
          "time", [](const PySession& p) { return p.session.time(); },
          "time of the latest tick [s] (NaN before the first)")
      .def_property_readonly("model",
                             [](const PySession& p) { return std::string(ModelName(p.kind)); })
      .def(
          "get_state",
          [](const PySession& p) {
            const SessionState st = p.session.GetState();
            std::string bytes(kStateBytes, '\0');
            std::memcpy(bytes.data(), &st.tag, sizeof st.tag);
            std::memcpy(bytes.data() + sizeof st.tag, st.bytes.data(), st.bytes.size());
            return pb::bytes(bytes);
          },
          "The session's complete state as bytes, for rollback (set_state); valid only for a "
          "session of the same configuration.")
      .def(
          "set_state",
          [](PySession& p, const pb::bytes& data) {
            const std::string bytes = data;
            if (bytes.size() != kStateBytes)
              throw InputError(fmt::format("state: expected the {} bytes of get_state() (got {})",
                                           kStateBytes, bytes.size()));
            SessionState st;
            std::memcpy(&st.tag, bytes.data(), sizeof st.tag);
            std::memcpy(st.bytes.data(), bytes.data() + sizeof st.tag, st.bytes.size());
            return p.session.SetState(st);
          },
          pb::arg("state"),
          "Restores a state of get_state(); False (state unchanged) when it came from a "
          "differently configured session.");
}

}  // namespace hrimpact::py
