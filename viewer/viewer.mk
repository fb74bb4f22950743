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
# C++ exceptions: emscripten's cost a JavaScript round trip per call made where a
# destructor might have to run, which made each request ~100x slower when every function
# could unwind. So the code a request's refusal unwinds through (the page's request
# parsing, the library's request layer, parameters, units, data readers and safety
# judgement: VIEWER_EH_SRCS) runs its destructors when a refusal unwinds through it, and a
# refused request releases everything it allocated (the browser test counts heapInUse()
# over 1000 refusals of 10 MB requests); the engine, which refuses nothing by throwing
# and runs the inner loops, catches nothing (one exception: the real-time session's
# constructor validates its config and holds ~3 kB of state, listed by its mangled names).
EM_UNWIND_CLEAN := \
  _ZN8hrimpact15RealtimeSessionC1ERKNS_14RealtimeConfigE \
  _ZN8hrimpact15RealtimeSessionC2ERKNS_14RealtimeConfigE
EM_COMMA := ,
EM_EXCEPTIONS := -sEXCEPTION_CATCHING_ALLOWED=[$(subst $() $(),$(EM_COMMA),$(strip $(EM_UNWIND_CLEAN)))]
EM_EXCEPTIONS_ALL := -sDISABLE_EXCEPTION_CATCHING=0
# -idirafter: Debian's headers (Boost, fmt, toml++, nlohmann) after emscripten's libc.
EM_CXXFLAGS := -std=c++20 -O3 -DNDEBUG -DFMT_HEADER_ONLY -Iinclude -Isrc \
  -DHRIMPACT_DATA_DIR='"/data"' -idirafter /usr/include -Wno-deprecated-declarations
# SINGLE_FILE: the .wasm is embedded in the JavaScript (the page opens from file://).
EM_LDFLAGS  := -O3 --bind $(EM_EXCEPTIONS_ALL) -sSINGLE_FILE=1 -sMODULARIZE=1 \
  -sEXPORT_NAME=createHrimpactModule -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,node
VIEWER_ENGINE_SRCS := $(addprefix src/,engine/simulate.cpp engine/realtime.cpp models/model.cpp \
  models/pmla.cpp models/human.cpp models/motion.cpp models/profile.cpp)
VIEWER_EH_SRCS := $(addprefix src/,core/request.cpp models/params.cpp data/params_io.cpp \
  data/campaign.cpp data/csv.cpp util/units.cpp util/file_io.cpp util/toml_read.cpp \
  core/metrics_json.cpp \
  safety/iso_data.cpp safety/iso_formulas.cpp safety/assessment.cpp safety/run_checks.cpp)
VIEWER_LIB_SRCS := $(VIEWER_ENGINE_SRCS) $(VIEWER_EH_SRCS)
VIEWER_WASM_SRCS := $(wildcard viewer/wasm/*.cpp)
VIEWER_OBJS := $(patsubst %.cpp,$(VIEWER_OBJ)/%.o,$(VIEWER_LIB_SRCS) $(VIEWER_WASM_SRCS))
VIEWER_JS_SRCS := $(wildcard viewer/src/*.js viewer/src/*.html viewer/src/*.css)

# Each object with its exception setting (see EM_UNWIND_CLEAN).
$(VIEWER_OBJ)/%.o: %.cpp viewer/viewer.mk
	@mkdir -p $(dir $@)
	$(EM_ENV) $(EMXX) $(EM_CXXFLAGS) \
	  $(if $(filter $<,$(VIEWER_ENGINE_SRCS)),$(EM_EXCEPTIONS),$(EM_EXCEPTIONS_ALL)) \
	  -MMD -MP -c $< -o $@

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
