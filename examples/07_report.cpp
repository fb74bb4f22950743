// 07: a report. BuildReport() judges a campaign by a parameter set: it simulates every
// experiment at its measured samples, draws the figures with gnuplot and writes one
// self-contained report.html. Here the bundled PMLA campaign is judged by the parameters
// it was generated with, so the validation errors are the sensor noise only.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "hrimpact/report/report.hpp"

namespace fs = std::filesystem;

int main() {
  // A fresh folder of this process's own: the listing below is what this run made.
  const fs::path out_dir =
      fs::temp_directory_path() / ("hrimpact_example_07_report." + std::to_string(getpid()));
  fs::remove_all(out_dir);

  hrimpact::report::ReportInput in;
  in.sections.push_back({.campaign_dir = "../data/campaigns/pmla",
                         .params_file = "07_report.toml",
                         .title = "PMLA, generating parameters",
                         .train = {"h20_a3"}});  // marked "train"; the others are held out
  in.out_dir = out_dir.string();
  in.title = "hrimpact example report";
  in.render.png = false;  // SVG only: the page inlines the SVGs
  hrimpact::report::ReportOutput out;
  try {
    out = hrimpact::report::BuildReport(in);
  } catch (const std::exception& e) {  // bad input, or gnuplot missing or failing
    std::fprintf(stderr, "report: %s\n", e.what());
    fs::remove_all(out_dir);
    return 2;
  }

  // The paper's time-series figures (measured vs model), the validation bar chart and
  // a peak-force heat map over the validated domain computed with the same parameters.
  std::printf("figures:\n");
  for (const auto& f : out.figures) std::printf("  %-20s %d series\n", f.id.c_str(), f.series);
  for (const auto& s : out.sections) {
    // Largest |error| of the held-out experiments, the figure a reader checks first.
    std::printf("section '%s': %zu experiments, held-out max |peak force error| %.2f %%\n",
                s.title.c_str(), s.rows.size(), s.held_out_max_abs_force_err);
  }

  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(out_dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), out_dir).generic_string());
  std::sort(files.begin(), files.end());
  std::printf("%zu files in the report folder:\n", files.size());
  for (const auto& f : files) std::printf("  %s\n", f.c_str());
  fs::remove_all(out_dir);
  return 0;
}
