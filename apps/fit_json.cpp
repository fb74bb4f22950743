// `hrimpact fit --json` written and read back: each key is listed once, in a visitor that
// both the writer and the reader walk.
#include "fit_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"

namespace hrimpact::cli {
namespace {

using nlohmann::json;

// The plain fields of each object with their keys: `f(key, member)`. (JSON objects are
// sorted by key, so this order is not the file's.)
struct SummaryFields {
  template <class S, class F>
  void operator()(S& s, F&& f) const {
    f("campaign", s.campaign), f("method", s.method), f("message", s.message);
    f("log_space", s.log_space), f("train", s.train), f("warnings", s.warnings);
    f("criterion_start", s.criterion_start), f("criterion_value", s.criterion_value);
    f("seconds", s.seconds), f("time_shifts", s.time_shifts), f("iterations", s.iterations);
    f("evaluations", s.evaluations), f("simulations", s.simulations);
    f("failed_simulations", s.failed_simulations);
  }
};

struct EstimateFields {
  template <class S, class F>
  void operator()(S& e, F&& f) const {
    f("name", e.name), f("unit", e.unit), f("start", e.start), f("value", e.value);
    f("lower", e.lower), f("upper", e.upper), f("at_bound", e.at_bound);
  }
};

struct IdentFields {
  template <class S, class F>
  void operator()(S& id, F&& f) const {
    f("names", id.names), f("sensitivity", id.sensitivity);
    f("singular_values", id.singular_values), f("correlation", id.correlation);
    f("flagged", id.flagged), f("weak", id.weak), f("identifiable", id.identifiable);
    f("at_bound", id.at_bound), f("std_error", id.std_error), f("ci95_low", id.ci_low);
    f("ci95_high", id.ci_high), f("residual_sigma", id.residual_sigma), f("note", id.note);
  }
};

struct CombinationFields {
  template <class S, class F>
  void operator()(S& c, F&& f) const {
    f("params", c.params), f("direction", c.direction), f("singular_value", c.singular_value);
  }
};

struct PairFields {
  template <class S, class F>
  void operator()(S& p, F&& f) const {
    f("a", p.a), f("b", p.b), f("r", p.r);
  }
};

struct DeterminedFields {
  template <class S, class F>
  void operator()(S& d, F&& f) const {
    f("name", d.name), f("unit", d.unit), f("value", d.value), f("ci95_low", d.ci_low);
    f("ci95_high", d.ci_high);
  }
};

// An object of the visited fields (NaN is written as null, as nlohmann does).
template <class Fields, class S>
json ToJson(const S& s) {
  json j = json::object();
  Fields{}(s, [&](const char* key, const auto& v) { j[key] = v; });
  return j;
}

template <class Fields, class V>
json ArrayJson(const std::vector<V>& v) {
  json a = json::array();
  for (const V& x : v) a.push_back(ToJson<Fields>(x));
  return a;
}

// Typed reads: an absent key keeps the default, a value of the wrong type is refused by
// the file and the field's path ("fit.json: parameters[2].value: expected a number").
struct Reader {
  const std::string& file;

  [[noreturn]] void Bad(const std::string& field, const char* expected) const {
    throw InputError(fmt::format("{}: {}: expected {}", file, field, expected));
  }
  void Convert(const json& v, const std::string& field, double& out) const {
    if (v.is_null()) {
      out = std::numeric_limits<double>::quiet_NaN();  // "not determined" is written as null
      return;
    }
    if (!v.is_number()) Bad(field, "a number");
    out = v.get<double>();
  }
  void Convert(const json& v, const std::string& field, long& out) const {
    if (!v.is_number_integer()) Bad(field, "an integer");
    out = v.get<long>();
  }
  void Convert(const json& v, const std::string& field, bool& out) const {
    if (!v.is_boolean()) Bad(field, "true or false");
    out = v.get<bool>();
  }
  void Convert(const json& v, const std::string& field, std::string& out) const {
    if (!v.is_string()) Bad(field, "a string");
    out = v.get<std::string>();
  }
  void Convert(const json& v, const std::string& field, std::vector<bool>& out) const {
    if (!v.is_array()) Bad(field, "an array");
    out.assign(v.size(), false);
    for (std::size_t i = 0; i < v.size(); ++i) {
      bool b = false;
      Convert(v[i], fmt::format("{}[{}]", field, i), b);
      out[i] = b;
    }
  }
  template <class T>
  void Convert(const json& v, const std::string& field, std::vector<T>& out) const {
    if (!v.is_array()) Bad(field, "an array");
    out.assign(v.size(), T{});
    for (std::size_t i = 0; i < v.size(); ++i)
      Convert(v[i], fmt::format("{}[{}]", field, i), out[i]);
  }
  // The visited fields of the object `v` at `path`.
  template <class Fields, class S>
  void Object(const json& v, const std::string& path, S& s) const {
    if (!v.is_object()) Bad(path.empty() ? "(top level)" : path, "an object");
    const std::string prefix = path.empty() ? "" : path + ".";
    Fields{}(s, [&](const char* key, auto& member) {
      if (v.contains(key) && !v[key].is_null()) Convert(v[key], prefix + key, member);
    });
  }
  template <class Fields, class V>
  void Array(const json& j, const char* key, const std::string& path, std::vector<V>& out) const {
    if (!j.contains(key)) return;
    const std::string field = path.empty() ? key : path + "." + key;
    if (!j[key].is_array()) Bad(field, "an array");
    out.assign(j[key].size(), V{});
    for (std::size_t i = 0; i < out.size(); ++i)
      Object<Fields>(j[key][i], fmt::format("{}[{}]", field, i), out[i]);
  }
};

json IdentJson(const Identifiability& id) {
  json j = ToJson<IdentFields>(id);
  j["unidentifiable"] = ArrayJson<CombinationFields>(id.unidentifiable);
  j["correlated"] = ArrayJson<PairFields>(id.correlated);
  j["combinations"] = ArrayJson<DeterminedFields>(id.combinations);
  j["std_error_kind"] = id.log_space ? "relative (of log p)" : "absolute";
  j["summary"] = IdentifiabilitySummary(id);
  return j;
}

// The identifiability, checked for the shapes IdentifiabilitySummary() indexes; the
// values and units of its parameters are the estimates'.
Identifiability ReadIdent(const Reader& r, const json& j, const FitSummary& s) {
  Identifiability id;
  r.Object<IdentFields>(j, "identifiability", id);
  r.Array<CombinationFields>(j, "unidentifiable", "identifiability", id.unidentifiable);
  r.Array<PairFields>(j, "correlated", "identifiability", id.correlated);
  r.Array<DeterminedFields>(j, "combinations", "identifiability", id.combinations);
  id.log_space = j.contains("std_error_kind") ? j["std_error_kind"] != "absolute" : s.log_space;
  const std::size_t n = id.names.size();
  for (const std::string& name : id.names) {
    const auto e = std::find_if(s.estimates.begin(), s.estimates.end(),
                                [&](const ParamEstimate& x) { return x.name == name; });
    id.value.push_back(e != s.estimates.end() ? e->value : std::nan(""));
    id.unit.push_back(e != s.estimates.end() ? e->unit : "");
  }
  bool square = id.correlation.size() == n;
  for (const auto& row : id.correlation) square = square && row.size() == n;
  for (const auto& c : id.unidentifiable) square = square && c.direction.size() == n;
  if (!square || id.std_error.size() != n || id.ci_low.size() != n || id.ci_high.size() != n ||
      id.sensitivity.size() != n)
    r.Bad("identifiability",
          "one value per name in sensitivity, std_error, ci95_low, ci95_high, "
          "correlation and each direction");
  return id;
}

}  // namespace

json FitSummaryJson(const FitSummary& s) {
  json j = ToJson<SummaryFields>(s);
  j["model"] = std::string(ModelName(s.params.kind()));
  j["criterion"] = std::string(CriterionName(s.criterion.kind));
  const Weights& w = s.criterion.weights;
  j["weights"] = {w.w_vel, w.w_force, w.w_disp, w.rho_vel, w.rho_force, w.rho_disp};
  j["converged"] = s.termination == TerminationType::kConvergence;
  j["termination"] = std::string(TerminationTypeName(s.termination));
  j["parameters"] = ArrayJson<EstimateFields>(s.estimates);
  j["identifiability"] = IdentJson(s.identifiability);
  return j;
}

FitSummary LoadFitSummaryJson(const std::string& path) {
  json j;
  try {
    j = json::parse(ReadFileBounded(path, kMaxJsonFileBytes, "a fit --json file"));
  } catch (const json::parse_error& e) {
    // The position only: the parser's message quotes the file's bytes.
    throw InputError(fmt::format("{}: not JSON (syntax error at byte {})", path, e.byte));
  }
  const Reader r{path};
  FitSummary s;
  r.Object<SummaryFields>(j, "", s);
  std::string model = "pmla", criterion = "normalized", termination;
  std::vector<double> w;
  bool converged = false;
  for (auto [key, out] : {std::pair{"model", &model}, std::pair{"criterion", &criterion},
                          std::pair{"termination", &termination}})
    if (j.contains(key)) r.Convert(j[key], key, *out);
  if (j.contains("weights")) r.Convert(j["weights"], "weights", w);
  if (j.contains("converged")) r.Convert(j["converged"], "converged", converged);
  const auto kind = ParseModelKind(model);
  if (!kind) r.Bad("model", "pmla or human");
  s.params = ModelParams(*kind);
  s.criterion = PresetCriterion(ParseCriterionKind(criterion, path + ": criterion"));
  if (!w.empty() && w.size() != 6) r.Bad("weights", "6 numbers");
  if (w.size() == 6) s.criterion.weights = {w[0], w[1], w[2], w[3], w[4], w[5]};
  s.termination = termination == TerminationTypeName(TerminationType::kFailure)
                      ? TerminationType::kFailure
                  : converged ? TerminationType::kConvergence
                              : TerminationType::kNoConvergence;
  r.Array<EstimateFields>(j, "parameters", "", s.estimates);
  for (const ParamEstimate& e : s.estimates)
    if (const int i = s.params.IndexOf(e.name); i >= 0)
      s.params.Set(static_cast<std::size_t>(i), e.value);
  if (j.contains("identifiability")) s.identifiability = ReadIdent(r, j["identifiability"], s);
  return s;
}

}  // namespace hrimpact::cli
