// The parameter-estimation criterion, docs/model.md §6 (paper eq. 15):
//
//   C = Σ_e [ Σ_{i∈T} Σ_q w_q (q_m(i) − q_e(i))²  +  Σ_q ρ_q |max_T q_m − max_T q_e| ]
//
// q ∈ {vel (ω for the PMLA when the campaign has it), F, disp}; T are the measured sample
// times from the onset (t = 0) to the end of the record; channels a campaign lacks drop out.
// Presets:
//  - paper: w_vel = w_F = 1, w_disp = 0, ρ = 1, 1, 1, raw SI units, raw sample maxima.
//  - normalized (default): each channel divided by its measured peak magnitude P_q (so the
//    weights are dimensionless), the squared sum averaged over T (experiments of any
//    length weigh alike), and the peak term squared like the rest:
//      C_e = Σ_q w_q (1/|T|) Σ_i ((q_m − q_e)/P_q)²  +  Σ_q ρ_q ((max_T q_m − q̃_e(t*))/P_q)²
//    with t* the model's argmax over T and q̃_e a Savitzky–Golay smoothed copy of the
//    measurement (quadratic, ±5 ms). [choice] The raw max_T q_e is biased upwards by noise
//    (most on plateaus such as the PMLA's final displacement) and a linear |.| peak term
//    of noise size outweighs the squared errors near the optimum, so that the fit chases
//    noise; this form is unbiased and equals the paper's when the model peaks where the
//    measurement does. w = 1, 1, 1, ρ = 1, 1, 1.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/campaign.hpp"

namespace hrimpact {

/// Criterion presets.
enum class CriterionKind { kPaper, kNormalized };
std::string_view CriterionName(CriterionKind k);

/// Weights of eq. 15: squared-error weights w and peak weights ρ per quantity.
struct Weights {
  double w_vel = 1, w_force = 1, w_disp = 1;
  double rho_vel = 1, rho_force = 1, rho_disp = 1;
};

/// A criterion definition.
struct CriterionSpec {
  CriterionKind kind = CriterionKind::kNormalized;
  Weights weights;
};
/// The preset's weights.
CriterionSpec PresetCriterion(CriterionKind kind);
/// Parses "paper" / "normalized" (throws InputError naming `flag`).
CriterionKind ParseCriterionKind(const std::string& text, std::string_view flag);
/// Parses "wv,wf,wd,rho1,rho2,rho3" (all finite, >= 0; throws InputError naming `flag`).
Weights ParseWeights(const std::string& text, std::string_view flag);

/// One experiment simulated at its measured times: the outcome of SimulateExperiment().
struct ExperimentRun {
  const SimResult* result = nullptr;  ///< the last attempt's result (lives in the SimData)
  int attempts = 0;                   ///< simulations run: 1, or 2 after a retry
  double rtol = 0;                    ///< relative tolerance of the last attempt
  /// The simulation succeeded and gave one sample per requested time.
  bool ok = false;
};

/// Simulates `scenario` and samples the solution at `times` (SimulateAt) with the one
/// retry policy of fits, validation and the report: a numerical failure (e.g. the
/// chattering guard at a marginal stick/slip switch, a step underflow) is retried once
/// at a 100x tighter tolerance (rtol / 100, not below 1e-12); invalid input is never
/// retried. `samples` receives one Sample per time when `ok`.
ExperimentRun SimulateExperiment(const ModelParams& params, const Scenario& scenario,
                                 std::span<const double> times, const SimOptions& options,
                                 SimData& ws, std::vector<Sample>& samples);

/// Per-thread scratch for criterion evaluations.
struct CriterionScratch {
  SimData ws;
  std::vector<Sample> samples;
  std::vector<double> times;
  long simulations = 0;         ///< simulations run with this scratch
  long failed_simulations = 0;  ///< of those, experiments that failed even after the retry
};

/// Evaluates the criterion of a set of experiments for candidate parameters. Immutable
/// after construction: Evaluate() may run concurrently with a scratch per thread.
class Criterion {
 public:
  /// `experiments` index into campaign.experiments. The options are those of each
  /// simulation (samples at the measured times are requested internally).
  Criterion(const Campaign& campaign, std::vector<std::size_t> experiments, CriterionSpec spec,
            Contact contact = Contact::kBilateral, SimOptions options = FitSimOptions());

  /// Fast simulation options for fits (rtol 1e-7).
  static SimOptions FitSimOptions();

  /// What an experiment whose simulation fails adds to the criterion.
  static constexpr double kFailedValue = 1e30;

  /// C(params): the sum over the experiments; +inf-like (kFailedValue) if a simulation fails.
  double Evaluate(const ModelParams& params, CriterionScratch& scratch) const;
  /// C_e of one experiment (position k in experiments()).
  double EvaluateOne(std::size_t k, const ModelParams& params, CriterionScratch& scratch) const;
  /// Weighted squared-error residuals of every experiment, concatenated:
  /// C's squared part = Σ r². Returns false if a simulation failed.
  bool Residuals(const ModelParams& params, CriterionScratch& scratch,
                 std::vector<double>& r) const;
  /// Number of residuals.
  std::size_t NumResiduals() const;

  const std::vector<std::size_t>& experiments() const { return experiments_; }
  const CriterionSpec& spec() const { return spec_; }
  /// Sub-sample alignment: experiment k's model time is t - shift (contact at t = shift
  /// after the detected onset) [s]. Default 0. Not thread-safe against Evaluate().
  void SetShift(std::size_t k, double shift) { data_[k].shift = shift; }
  double Shift(std::size_t k) const { return data_[k].shift; }
  /// Median sample spacing of experiment k [s].
  double SampleSpacing(std::size_t k) const { return data_[k].dt; }

  /// The velocity channel compared for this campaign's model (omega or vel).
  Channel VelChannel(std::size_t k) const { return data_[k].vel_channel; }

 private:
  struct Data {
    Scenario scenario;
    std::vector<double> times;                 // from the onset on [s]
    std::array<std::vector<double>, 3> meas;   // vel, force, disp (empty if absent)
    std::array<double, 3> w{}, rho{}, rho2{};  // per quantity, already scaled
    std::array<double, 3> meas_max{};          // max_T q_e (robust for normalized)
    std::array<double, 3> scale{};             // P_q (1 for paper)
    Channel vel_channel = Channel::kVel;
    double inv_n = 1;                           // 1/|T| (normalized) or 1
    std::array<std::vector<double>, 3> smooth;  // smoothed measurement (normalized peaks)
    double shift = 0, dt = 0;
  };
  bool Simulate(std::size_t k, const ModelParams& p, CriterionScratch& s) const;
  std::vector<std::size_t> experiments_;
  CriterionSpec spec_;
  SimOptions options_;
  std::vector<Data> data_;
};

/// Model value of a channel in a sample.
double ChannelValue(const Sample& s, Channel c);

/// The peak (maximum) of a noisy measured signal without the upward bias of the raw
/// maximum: a least-squares quadratic over the contiguous samples around the maximum of a
/// Savitzky–Golay smoothed copy (±half_width) that lie within max(4 noise, 2 %) of it;
/// its vertex if it lies inside, else its largest value there. On a plateau this is the
/// plateau's mean level, on a rounded peak its top. `noise` is the sensor's σ (0: none).
double RobustPeak(const std::vector<double>& x, int half_width, double noise);

/// Savitzky–Golay (quadratic, 2k+1 points) smoothed copy, edges by shrinking windows.
std::vector<double> SavitzkyGolay(const std::vector<double>& x, int half_width);

}  // namespace hrimpact
