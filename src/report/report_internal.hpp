// The report's private parts, shared by report.cpp (loading, validation, the page),
// report_figures.cpp (the figures) and report_html.cpp (tables and HTML pieces).
#pragma once

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/report/report.hpp"
#include "hrimpact/safety/iso.hpp"

namespace hrimpact::report::detail {

namespace fs = std::filesystem;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The models' validated domain (docs/model.md §9.4): stop depth [mm] x deceleration
/// [m/s^2], drawn as a box on the heat maps and the grid of the computed maps.
inline constexpr double kDomainDepthMin = 5, kDomainDepthMax = 30;
inline constexpr double kDomainDecelMin = 1, kDomainDecelMax = 5;

inline std::string Fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}g}", v, digits);
}

inline std::string Fixed2(double v) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.2f}", v);
}

inline std::string Pct(double v) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:+.2f}", v);
}

/// An experiment's measured and model traces (t >= 0).
struct Traces {
  std::vector<double> t;  // [s], t >= 0 part of the experiment
  std::array<std::vector<double>, kNumChannels> meas, model;
};

/// One section, loaded and validated.
struct Loaded {
  Section in;
  Campaign campaign;
  std::vector<std::size_t> exps;  // experiment indices in this section
  ModelParams params;
  std::optional<ModelParams> truth;
  std::set<std::string> train;
  std::vector<Traces> traces;  // per exps entry
  std::string title;
  std::string id;
  SectionOut out;
};

/// A figure to render and its caption.
struct FigureJob {
  plot::Figure fig;
  std::string caption;
};

/// Peak force over depth x deceleration.
struct Grid {
  std::string label;
  std::vector<double> depths_mm, decels, peak;  // peak[iy * nx + ix]
};

/// The ISO/TS 15066 limits drawn on the heat maps.
struct MapLimits {
  ForceLimit force;            ///< transient force limit, and p x A with an area
  std::string region;          ///< region name
  std::string standard;        ///< e.g. "ISO/TS 15066:2016"
  std::optional<double> area;  ///< [cm^2]
};

// report_figures.cpp
std::vector<FigureJob> SectionFigures(const Loaded& L);
Grid GridFromSweep(const SweepInput& s, std::size_t index);
Grid GridFromModel(const ModelParams& params, const std::string& label);
FigureJob HeatFigure(const Grid& g, std::size_t index, const MapLimits& lim);

// report_html.cpp
extern const char* kCss;
std::string InlineSvg(std::string svg, const std::string& prefix);
std::string ParamTable(const Loaded& L);
std::string FitBlock(const Loaded& L);
std::string IdentifiabilityNotes(const Loaded& L);
std::string ValidationTable(const SectionOut& s);
/// The "Robot motion" section: input.motion judged with each section's parameters.
std::string MotionHtml(const ReportInput& input, const std::vector<Loaded>& secs,
                       const IsoData& iso);
/// A figure's <figure> block: `svg_text` (Render()'s SVG) inlined, the files linked.
std::string FigureHtml(const FigureOut& f, const std::string& svg_text, const fs::path& out_dir);

/// A robot map's heat maps (RobotMapFigure: with a model its limit, then ISO's speed) and
/// captions; the numbers beside them (an HTML table); the heading and text above them
/// (report_robot.cpp).
std::vector<FigureJob> RobotMapJobs(const RobotMapInput& in, std::size_t index);
std::string RobotMapNumbersHtml(const RobotMapInput& in);
std::string RobotMapsIntro();

/// The "Robot mass" figure (src/report/report_mass.cpp): peak force against contact speed
/// per mass, the model's with `params` and ISO/TS 15066 A.3's spring model of `region`,
/// the transient `limit`. Throws InputError naming "mass_study".
FigureJob MassStudyFigure(const MassStudyInput& in, const ModelParams& params,
                          const BodyRegion& region, const ForceLimit& limit);
std::string MassStudyIntro();

}  // namespace hrimpact::report::detail
