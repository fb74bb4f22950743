// The metrics JSON of `simulate --metrics-json`, shared by every front end.
#include "hrimpact/safety/metrics_json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"
#include "safety/robot_body_json.hpp"
#include "util/json_null.hpp"

namespace hrimpact {
namespace {

void MotionKeys(const RobotMotion& r, nlohmann::json& j) {
  j["motion"] = std::string(MotionKindName(r.kind));
  const bool decel = r.kind == MotionKind::kDecel;
  j["depth"] = decel ? nlohmann::json(r.depth) : nlohmann::json(nullptr);
  j["decel"] = decel ? nlohmann::json(r.decel) : nlohmann::json(nullptr);
  if (r.kind == MotionKind::kReactive) {
    j["speed"] = r.reactive.speed;
    j["detect_force"] = r.reactive.detect_force;
    j["latency"] = r.reactive.latency;
    j["brake"] = r.reactive.brake;
    j["after"] = std::string(AfterStopName(r.reactive.after));
    j["retract_speed"] = r.reactive.after == AfterStop::kRetract
                             ? nlohmann::json(r.reactive.retract_speed)
                             : nlohmann::json(nullptr);
  } else if (r.kind == MotionKind::kProfile && r.profile) {
    j["knots"] = r.profile->t.size();
  }
}

}  // namespace

std::vector<std::string> ResultWarnings(ModelKind kind, const Scenario& sc, const SimResult& res) {
  // The validated domain's findings are CheckRun's, for every motion (its words are the
  // assessment's too); the motion's own findings follow.
  std::vector<std::string> w = CheckRun(kind, sc, res.metrics).domain;
  const Metrics& m = res.metrics;
  if (sc.robot.kind == MotionKind::kReactive) {
    if (!m.t_detect)
      w.push_back(fmt::format("not detected: F stayed below {:g} N up to t_end = {:g} s",
                              sc.robot.reactive.detect_force, sc.t_end));
    else if (!m.t_stop || *m.t_stop > sc.t_end)
      w.push_back(fmt::format("truncated: the robot is still braking at t_end = {:g} s", sc.t_end));
  } else if (sc.robot.kind == MotionKind::kProfile && sc.robot.StopTime() > sc.t_end) {
    w.push_back(
        fmt::format("truncated: t_end = {:g} s ends before the profile's last knot "
                    "({:g} s)",
                    sc.t_end, sc.robot.StopTime()));
  }
  return w;
}

namespace {

nlohmann::json MetricsObject(ModelKind kind, std::optional<ContactLaw> law, const Scenario& sc,
                             const SimResult& res) {
  const Metrics& m = res.metrics;
  nlohmann::json j;
  j["model"] = std::string(ModelName(kind));
  j["contact"] = std::string(ContactName(sc.contact));
  if (law && *law != ContactLaw::kKelvinVoigt) j["contact_law"] = std::string(ContactLawName(*law));
  MotionKeys(sc.robot, j);
  j["t_end"] = sc.t_end;
  j["v_init"] = m.v_init;
  j["t_imp"] = util::FiniteOrNull(m.t_imp);
  j["peak_force"] = m.peak_force;
  j["t_peak_force"] = m.t_peak_force;
  j["peak_vel"] = m.peak_vel;
  j["t_peak_vel"] = m.t_peak_vel;
  j["max_disp"] = m.max_disp;
  j["t_max_disp"] = m.t_max_disp;
  j["final_force"] = m.final_force;
  j["final_disp"] = m.final_disp;
  j["max_rotation"] = m.max_rotation;
  j["t_detect"] = m.t_detect;
  j["t_react"] = m.t_react;
  j["t_stop"] = m.t_stop;
  j["stop_depth"] = m.stop_depth;
  detail::RobotBodyKeys(sc.robot, m, j);
  j["switches"] = m.switches;
  j["steps"] = m.steps;
  j["rhs_evals"] = m.rhs_evals;
  j["status"] = std::string(SimStatusName(res.status));
  j["warnings"] = ResultWarnings(kind, sc, res);
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : res.events)
    ev.push_back({{"t", e.t}, {"kind", std::string(EventKindName(e.kind))}, {"joint", e.joint}});
  j["events"] = ev;
  return j;
}

}  // namespace

std::string MetricsJson(ModelKind kind, const Scenario& sc, const SimResult& res, int indent) {
  return MetricsObject(kind, std::nullopt, sc, res).dump(indent);
}

std::string MetricsJson(const ModelParams& params, const Scenario& sc, const SimResult& res,
                        int indent) {
  return MetricsObject(params.kind(), params.contact_law(), sc, res).dump(indent);
}

}  // namespace hrimpact
