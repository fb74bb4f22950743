// The library's surface in the browser (embind): a few calls taking a JSON request and
// returning JSON text, so that every number the page shows — simulation, metrics,
// verdicts — comes from the same C++ as the command-line tool (docs/viewer.md).
//
//   simulate(request)  -> metrics JSON (the `simulate --metrics-json` object) or
//                         {"error": reason}; the samples stay in the module for samples()
//   simulateBinary()   -> the same from the request buffer, answered in typed arrays: ""
//                         or the reason (binary.hpp); binaryLayout() describes the buffers
//   samples()          -> Float64Array view of the last samples, column-major
//                         (kSampleColumns, each sampleCount() long); valid until the next call
//   defaults(model)    -> the model's parameters: name, unit, meaning, default value; or
//                         defaults({"model", "contact_law"}) those of a tissue law
//   catalog(), experiment(request) -> the bundled campaigns, fits, ISO regions (catalog.hpp)
//   assess(request)    -> the verdict of the request's impact (assess.hpp)
//   sessionStart(config), sessionStep(t, s, v), sessionTicks(knots), sessionReset(),
//   profileCsv(knots)  -> drive mode's real-time session (session.hpp)
//
// Exceptions: emscripten's C++ exceptions cost a JavaScript round trip per call made
// where a destructor might have to run, which made each request ~100x slower than
// native. Only Guarded() catches (EXCEPTION_CATCHING_ALLOWED in viewer/viewer.mk); a
// refused input unwinds to it without running the destructors in between, except in the
// few functions viewer.mk lists: a refused session start leaks nothing (the browser test
// counts heapInUse() over 1000); a refused simulation or assessment still leaks what the
// frames in between held (~70 bytes for a refused depth, ~600 for an unknown region).
#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <malloc.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "assess.hpp"
#include "binary.hpp"
#include "catalog.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/safety/metrics_json.hpp"
#include "hrimpact/util/error.hpp"
#include "request.hpp"
#include "session.hpp"

using Handler = std::string (*)(const std::string&);

// The one function that catches C++ exceptions: runs `fn` on `in`; false and the reason
// in `out` when it threw.
extern "C" __attribute__((noinline)) bool hrimpact_wasm_guard(Handler fn, const std::string* in,
                                                              std::string* out) {
  try {
    *out = fn(*in);
    return true;
  } catch (const std::exception& e) {
    *out = e.what();
    return false;
  }
}

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

std::string Error(const std::string& reason) { return json{{"error", reason}}.dump(); }

// Runs a handler; a thrown error becomes {"error": reason}.
template <Handler fn>
std::string Guarded(const std::string& request) {
  std::string out;
  if (!hrimpact_wasm_guard(fn, &request, &out)) return Error(out);
  return out;
}

std::string SimulateImpl(const std::string& request) {
  const Request req = BuildRequest(ParseRequestSpec(ParseObject(request), kSimulateFields));
  const SimResult& res = RunRequest(req);
  return MetricsJson(req.params, req.scenario, res, /*indent=*/-1);
}

emscripten::val Samples() {
  const std::vector<double>& data = SampleData();
  return emscripten::val(emscripten::typed_memory_view(data.size(), data.data()));
}

int SampleRows() { return static_cast<int>(SampleCount()); }

// The binary simulate: "" when done, else the reason.
std::string SimulateBinaryGuarded() {
  static const std::string unused;
  std::string out;
  if (!hrimpact_wasm_guard(&SimulateBinary, &unused, &out)) return out.empty() ? "refused" : out;
  return "";
}

std::string SampleColumns() {
  json cols = json::array();
  for (auto c : kSampleColumns) cols.push_back(std::string(c));
  return cols.dump();
}

std::string DefaultsImpl(const std::string& model) {
  // A model's name, or {"model": ..., "contact_law": ...} (docs/model.md §12's parameters).
  ModelParams p(ModelKind::kPmla);
  if (!model.empty() && model.front() == '{') {
    const json req = ParseObject(model);
    static constexpr std::string_view kFields[] = {"model", "contact_law"};
    RefuseUnknownFields(req, kFields);
    const auto law = StringField(req, "contact_law");
    p = ModelParams(RequireModel(StringField(req, "model")),
                    law ? ContactLawField(*law) : ContactLaw::kKelvinVoigt);
  } else {
    p = ModelParams(RequireModel(model));
  }
  json out = json::array();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const ParamInfo& info = p.Info()[i];
    out.push_back({{"name", std::string(info.name)},
                   {"unit", std::string(info.unit)},
                   {"meaning", std::string(info.meaning)},
                   {"fitted", info.fitted},
                   {"value", p.Get(i)}});
  }
  return out.dump();
}

std::string CatalogImpl(const std::string&) { return CatalogJson().dump(); }

std::string BinaryLayoutImpl(const std::string&) { return BinaryLayout(); }

std::string ExperimentImpl(const std::string& request) {
  return ExperimentJson(ParseObject(request)).dump();
}

// Bytes of the module's heap in use (malloc's count): a leak shows as growth.
double HeapInUse() { return static_cast<double>(mallinfo().uordblks); }

}  // namespace
}  // namespace hrimpact::wasm

EMSCRIPTEN_BINDINGS(hrimpact) {
  using namespace hrimpact::wasm;
  emscripten::function("simulate", &Guarded<&SimulateImpl>);
  emscripten::function("samples", &Samples);
  emscripten::function("sampleCount", &SampleRows);
  emscripten::function("sampleColumns", &SampleColumns);
  emscripten::function("simulateBinary", &SimulateBinaryGuarded);
  emscripten::function("binaryLayout", &Guarded<&BinaryLayoutImpl>);
  emscripten::function("defaults", &Guarded<&DefaultsImpl>);
  emscripten::function("catalog", &Guarded<&CatalogImpl>);
  emscripten::function("experiment", &Guarded<&ExperimentImpl>);
  emscripten::function("assess", &Guarded<&AssessJson>);
  emscripten::function("sessionStart", &Guarded<&SessionStart>);
  emscripten::function("sessionStep", &SessionStep);
  emscripten::function("sessionTicks", &SessionTicks);
  emscripten::function("knotBuffer", &KnotBuffer);
  emscripten::function("sessionTicksBuffered", &SessionTicksBuffered);
  emscripten::function("sessionReset", &SessionReset);
  emscripten::function("profileCsv", &ProfileCsv);
  emscripten::function("heapInUse", &HeapInUse);
}
