# make viewer: out/viewer/index.html, one self-contained page (docs/viewer.md).
# The library's simulation sources compiled to WebAssembly with emscripten (only what the
# page calls: no optimizer, no NLopt/Eigen), then bundled with three.js by esbuild and
# inlined into the page by viewer/build.mjs.
VIEWER_OUT  ?= out/viewer
VIEWER_OBJ  := $(VIEWER_OUT)/obj
# Debian's emscripten finds its node modules (acorn, ...) there; its cache is frozen, so
# EM_CACHE stays unset.
EM_ENV      := NODE_PATH=/usr/share/nodejs
EMXX        ?= em++
# C++ exceptions are caught in one function only (viewer/wasm/bindings.cpp says why).
# The functions below also run their destructors when a refusal unwinds through them,
# so that a refused session start (or a refused parameter, model or contact name) leaks
# nothing: the real-time session's constructor (its state, ~3 kB), the page's
# sessionStart and its request parsing, and the parsers of a parameter setting, a model
# and a contact name. Their cost is paid where a call with live objects is made: once per
# drive, and on a simulation only in the parameter setting (two calls per parameter that
# differs from the model's default). Mangled names: the allow list matches symbol names.
EM_NLOHMANN := N8nlohmann16json_abi_v3_11_210basic_jsonINSt3__23mapENS5_6vectorENS5_12basic_stringIcNS5_11char_traitsIcEENS5_9allocatorIcEEEEbxydSB_NS3_14adl_serializerENS7_IhNSB_IhEEEEEE
EM_STRING := NSt3__212basic_stringIcNS1_11char_traitsIcEENS1_9allocatorIcEEEE
EM_UNWIND_CLEAN := \
  _ZN8hrimpact15RealtimeSessionC1ERKNS_14RealtimeConfigE \
  _ZN8hrimpact15RealtimeSessionC2ERKNS_14RealtimeConfigE \
  _ZN8hrimpact4wasm12SessionStartERK$(EM_STRING) \
  _ZN8hrimpact4wasm11ParseObjectERK$(EM_STRING) \
  _ZN8hrimpact4wasm10LoadParamsENS_9ModelKindERK$(EM_NLOHMANN) \
  _ZN8hrimpact4wasm12_GLOBAL__N_19ParamSetsERK$(EM_NLOHMANN) \
  _ZN8hrimpact4wasm12_GLOBAL__N_16NumberERK$(EM_NLOHMANN)PKcd \
  _ZN8hrimpact12ApplySettingERNS_11ModelParamsENSt3__217basic_string_viewIcNS2_11char_traitsIcEEEES6_ \
  _ZN8hrimpact3cli14ParseModelFlagERK$(EM_STRING) \
  _ZN8hrimpact3cli16ParseContactFlagERK$(EM_STRING)
EM_COMMA := ,
EM_EXCEPTIONS := -sEXCEPTION_CATCHING_ALLOWED=[hrimpact_wasm_guard$(EM_COMMA)$(subst $() $(),$(EM_COMMA),$(strip $(EM_UNWIND_CLEAN)))]
# -idirafter: Debian's headers (Boost, fmt, toml++, nlohmann) after emscripten's libc.
EM_CXXFLAGS := -std=c++20 -O3 -DNDEBUG -DFMT_HEADER_ONLY $(EM_EXCEPTIONS) -Iinclude -Isrc -Iapps \
  -DHRIMPACT_DATA_DIR='"/data"' -idirafter /usr/include -Wno-deprecated-declarations
# SINGLE_FILE: the .wasm is embedded in the JavaScript (the page opens from file://).
EM_LDFLAGS  := -O3 --bind $(EM_EXCEPTIONS) -sSINGLE_FILE=1 -sMODULARIZE=1 \
  -sEXPORT_NAME=createHrimpactModule -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,node
VIEWER_LIB_SRCS := $(addprefix src/,engine/simulate.cpp engine/realtime.cpp models/model.cpp \
  models/pmla.cpp models/human.cpp models/params.cpp models/motion.cpp models/profile.cpp \
  data/params_io.cpp data/campaign.cpp data/csv.cpp util/units.cpp util/file_io.cpp \
  util/toml_read.cpp \
  core/metrics_json.cpp \
  safety/iso_data.cpp safety/iso_formulas.cpp safety/assessment.cpp safety/run_checks.cpp) \
  apps/cli_common.cpp apps/motion_flags.cpp
VIEWER_WASM_SRCS := $(wildcard viewer/wasm/*.cpp)
VIEWER_OBJS := $(patsubst %.cpp,$(VIEWER_OBJ)/%.o,$(VIEWER_LIB_SRCS) $(VIEWER_WASM_SRCS))
VIEWER_JS_SRCS := $(wildcard viewer/src/*.js viewer/src/*.html viewer/src/*.css)

$(VIEWER_OBJ)/%.o: %.cpp viewer/viewer.mk
	@mkdir -p $(dir $@)
	$(EM_ENV) $(EMXX) $(EM_CXXFLAGS) -MMD -MP -c $< -o $@

-include $(VIEWER_OBJS:.o=.d)

.PHONY: viewer viewer-page

# The bundled data (the module's file system under /data): the ISO body model, two
# campaigns and their fits, made by the native tool (the viewer shows the library's fit).
HRIMPACT_CLI ?= $(BUILD)/bin/hrimpact
VIEWER_FITS  := $(VIEWER_OUT)/fits/pmla.toml $(VIEWER_OUT)/fits/human_S1.toml
VIEWER_DATA  := data/iso15066.toml $(wildcard data/campaigns/pmla/* data/campaigns/human/S1/*)
EM_EMBED     := --embed-file data/iso15066.toml@/data/iso15066.toml \
  --embed-file data/campaigns/pmla@/data/campaigns/pmla \
  --embed-file data/campaigns/human/S1@/data/campaigns/human/S1 \
  --embed-file $(VIEWER_OUT)/fits@/data/fits

$(VIEWER_OUT)/fits/pmla.toml: $(HRIMPACT_CLI) $(wildcard data/campaigns/pmla/*)
	@mkdir -p $(dir $@)
	$(HRIMPACT_CLI) fit --campaign data/campaigns/pmla --train h20_a3 --quiet --output $@

$(VIEWER_OUT)/fits/human_S1.toml: $(HRIMPACT_CLI) $(wildcard data/campaigns/human/S1/*)
	@mkdir -p $(dir $@)
	$(HRIMPACT_CLI) fit --campaign data/campaigns/human/S1 --train h20_a3 \
	  --start data/campaigns/human/S1/start.toml --quiet --output $@

# A name of EM_UNWIND_CLEAN that no object defines (a function renamed or retyped) would
# silently bring the leak back: the link refuses it.
EMNM ?= emnm
$(VIEWER_OUT)/hrimpact_wasm.js: $(VIEWER_OBJS) $(VIEWER_FITS) $(VIEWER_DATA)
	@defined="$$($(EM_ENV) $(EMNM) $(VIEWER_OBJS) | awk '$$2 == "T" || $$2 == "t" {print $$3}')"; \
	for n in $(EM_UNWIND_CLEAN); do echo "$$defined" | grep -qxF "$$n" || \
	  { echo "viewer/viewer.mk: EM_UNWIND_CLEAN names $$n, which no object defines" >&2; exit 1; }; done
	$(EM_ENV) $(EMXX) $(EM_LDFLAGS) $(VIEWER_OBJS) $(EM_EMBED) -o $@

node_modules/.package-lock.json: package.json package-lock.json
	PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund

$(VIEWER_OUT)/index.html: $(VIEWER_OUT)/hrimpact_wasm.js node_modules/.package-lock.json \
  $(VIEWER_JS_SRCS) viewer/build.mjs
	node viewer/build.mjs $(VIEWER_OUT)

# The native tool first (it makes the fits), then the page.
viewer: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target hrimpact_cli
	$(MAKE) --no-print-directory viewer-page

# The page alone, the native tool being built (the test fixture's entry point).
viewer-page: $(VIEWER_OUT)/index.html
