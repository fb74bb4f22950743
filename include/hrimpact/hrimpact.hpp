// Everything public in one include, layer by layer (docs/architecture.md):
//   core        models, parameters, motions, simulation, the real-time session, units
//   data        campaigns, CSV, parameter files, synthetic experiments
//   estimation  the criterion, fitting, identifiability, validation
//   sweep       parameter sweeps
//   safety      ISO/TS 15066 data, formulas, verdicts and limits
//   report      figures and the HTML report
//   fmu, util   FMI 2.0 export; files written atomically
#pragma once

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/metrics_json.hpp"
#include "hrimpact/core/model.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/core/robot.hpp"
#include "hrimpact/core/sample_columns.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/core/version.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/csv.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/estimation/criterion.hpp"
#include "hrimpact/estimation/fit.hpp"
#include "hrimpact/estimation/optimize.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/report/citation.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/report/report.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/file_io.hpp"
