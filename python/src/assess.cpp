// hrimpact.assess / hrimpact.limit: the library's one verdict function (Assess, LimitDepth)
// on the arguments of `hrimpact assess` / `limit`, returning their --json objects.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bind.hpp"
#include "cli_common.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"

namespace hrimpact::py {

namespace {

// What assess and limit share: the model, the deceleration, the region and its data.
struct SafetyArgs {
  ModelKind kind = ModelKind::kPmla;
  Scenario scenario;
  AssessOptions options;
  IsoData iso;
  ModelParams params;
};

// In the tool's order: the flags' values, the region against the data (a bad region or
// area fails before parameters are loaded), then the parameters.
SafetyArgs ParseSafetyArgs(const std::string& model, const pb::handle& decel,
                           const std::string& region, const pb::handle& area,
                           const std::string& site, const pb::handle& params,
                           const pb::object& iso_data, bool allow_other_region) {
  SafetyArgs s;
  s.kind = ModelArg(model);
  s.scenario.robot.decel =
      WithKwargNames([&] { return cli::ParseDecel(FlagText(decel), "decel"); });
  s.options.region = region;
  s.options.site = site;
  s.options.area = cli::ParseArea(FlagText(area), "area");
  s.options.allow_other_region = allow_other_region;
  s.iso = LoadIsoData(iso_data.is_none() ? DefaultIsoData() : PathArg(iso_data));
  (void)ResolveRegion(s.iso, s.options);
  s.params = ParamsArg(s.kind, params);
  return s;
}

// Runs `judge(ws, status, message)` (returning the --json text) without the GIL; a
// failed simulation raises SimulationError naming its status.
template <class F>
pb::object Judged(F&& judge) {
  SimStatus status = SimStatus::kOk;
  std::string message, json;
  {
    pb::gil_scoped_release nogil;
    SimData ws;
    json = judge(ws, status, message);
  }
  if (status != SimStatus::kOk) RaiseSimulationError(status, message);
  return JsonToPy(nlohmann::json::parse(json));
}

constexpr const char* kSafetyArgs = R"(
  model         "pmla" | "human"
  decel         deceleration a after contact [m/s^2] (or a string with a unit)
  region        ISO/TS 15066 body region (hrimpact.iso.regions(); the models are of the
                "lower-arm": another one needs allow_other_region=True and says so)
  area          contact area A [cm^2] (adds the pressure criteria); None: forces only
  site          specific area of the region ("": the one with the lowest pressure)
  params        None (defaults), a parameter file path, or a dict name -> value
  t_end         end time [s]; None: the robot's stop + 0.5 s settling (F(t_end) is the
                clamping force)
  iso_data      ISO body-model data file (None: the bundled iso15066.toml)
Raises InputError (bad input: the library's one-line message naming the argument) or
SimulationError (the simulation failed; .status names it).)";

}  // namespace

void RegisterAssess(pb::module_& m) {
  m.def(
      "assess",
      [](const std::string& model, const pb::object& depth, const pb::object& speed,
         const pb::object& decel, const std::string& region, const pb::object& area,
         const std::string& site, const pb::object& params, const pb::object& t_end,
         const pb::object& iso_data, bool allow_other_region) {
        SafetyArgs s =
            ParseSafetyArgs(model, decel, region, area, site, params, iso_data, allow_other_region);
        Scenario& sc = s.scenario;
        WithKwargNames([&] {
          sc.robot.depth = cli::ResolveDepth(FlagText(depth), FlagText(speed), sc.robot.decel);
          sc.t_end = cli::EndTimeOrSettled(!t_end.is_none(), FlagText(t_end), sc.robot);
          return 0;
        });
        return Judged([&](SimData& ws, SimStatus& status, std::string& message) {
          const Assessment a = Assess(s.params, sc, s.iso, s.options, ws);
          status = a.status;
          message = a.message;
          return status == SimStatus::kOk ? AssessmentJson(a, -1) : std::string();
        });
      },
      pb::arg("model"), pb::kw_only(), pb::arg("depth") = pb::none(), pb::arg("speed") = pb::none(),
      pb::arg("decel"), pb::arg("region"), pb::arg("area") = pb::none(), pb::arg("site") = "",
      pb::arg("params") = pb::none(), pb::arg("t_end") = pb::none(),
      pb::arg("iso_data") = pb::none(), pb::arg("allow_other_region") = false,
      (std::string(
           "Simulates one impact (the decel motion) and judges it against the ISO/TS 15066 "
           "limits (`hrimpact assess --json`): a dict with the verdict ('PASS', 'FAIL', "
           "'INVALID'), its reasons, every criterion (value, limit, margin [%], source), the "
           "metrics and the warnings.\n\n"
           "  depth         stop depth h [m] (or \"20mm\")\n"
           "  speed         contact speed v [m/s] instead of depth (h = v^2/(2a))") +
       kSafetyArgs)
          .c_str());

  m.def(
      "limit",
      [](const std::string& model, const pb::object& decel, const std::string& region,
         const pb::object& area, const std::string& site, const pb::object& max_depth,
         const pb::object& max_speed, const pb::object& params, const pb::object& t_end,
         const pb::object& iso_data, bool allow_other_region) {
        SafetyArgs s =
            ParseSafetyArgs(model, decel, region, area, site, params, iso_data, allow_other_region);
        Scenario& sc = s.scenario;
        LimitOptions lim;
        lim.settled_window = t_end.is_none();
        WithKwargNames([&] {
          if (!lim.settled_window) sc.t_end = cli::ParseEndTime(FlagText(t_end), "--t-end");
          lim.max_depth = cli::ParseLimitMaxDepth(FlagText(max_depth), FlagText(max_speed),
                                                  sc.robot.decel, lim.max_depth);
          return 0;
        });
        return Judged([&](SimData& ws, SimStatus& status, std::string& message) {
          const LimitResult r = LimitDepth(s.params, sc, s.iso, s.options, lim, {}, ws);
          status = r.status;
          message = r.message;
          return status == SimStatus::kOk ? LimitJson(r, -1) : std::string();
        });
      },
      pb::arg("model"), pb::kw_only(), pb::arg("decel"), pb::arg("region"),
      pb::arg("area") = pb::none(), pb::arg("site") = "", pb::arg("max_depth") = pb::none(),
      pb::arg("max_speed") = pb::none(), pb::arg("params") = pb::none(),
      pb::arg("t_end") = pb::none(), pb::arg("iso_data") = pb::none(),
      pb::arg("allow_other_region") = false,
      (std::string(
           "The largest stop depth [m] whose full ISO/TS 15066 verdict (transient and "
           "quasi-static) is PASS for the deceleration (`hrimpact limit --json`): a dict with "
           "depth [m] and speed [m/s] (None when no depth passes or the bound is the "
           "search's range), bound ('fail', 'invalid', 'range', 'none'), the assessment at "
           "the depth and beyond it, and the search's figures.\n\n"
           "  max_depth     upper end of the search [m] (default 0.05; or \"50mm\")\n"
           "  max_speed     upper end as a contact speed v [m/s] instead (h = v^2/(2a))\n"
           "  t_end         None: each candidate depth gets its settled window; a number: "
           "that window [s] for every depth") +
       kSafetyArgs)
          .c_str());
}

}  // namespace hrimpact::py
