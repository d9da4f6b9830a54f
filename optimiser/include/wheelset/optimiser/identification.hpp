#pragma once
// Identification of model parameters from measurements (issue 8 §3), on the least-squares layer
// (least_squares.hpp) and the analysis case (wheelset/case/): every trial point is a copy of the
// caller's AnalysisCase with the free values set by name (AnalysisCase::set), so any
// parameter-file key and any numeric case field can be fitted, and the models are assembled by
// the library exactly as for every other route.
//
// Measurement files (CSV, parsed strictly; errors name file:line, the column and the rule):
//   '#' lines: what was measured (kept as the measurement's description); then a header naming
//   each column's quantity and unit; then one row per point. Numbers must be finite.
//   Frequency responses (kinds rail*, torsion-*, bending-*):
//     frequency_hz                       (required, first, > 0, strictly increasing)
//     one magnitude column (required), which fixes the quantity fitted:
//       rail and bending  receptance_m_per_n | mobility_m_per_n_s | accelerance_m_per_n_s2
//       torsion           receptance_rad_per_n_m | mobility_rad_per_n_m_s | accelerance_rad_per_n_m_s2
//     phase_rad          (optional) phase of the same quantity, x(t) = Re{X e^{+i w t}}
//     sigma_rel          (optional, > 0) relative standard error of the magnitude; default
//                        IdentificationOptions::default_sigma_rel
//     sigma_phase_rad    (optional, > 0) standard error of the phase; default sigma_rel (a
//                        relative error d of a complex value moves ln|H| and arg H by ~d each)
//   Natural frequencies (kind frequencies): header quantity,value_hz,sigma_hz; one quantity per
//     row, names from naturalFrequencyQuantities() (each at most once).
//   Axle-box acceleration RMS (kind axle-box): header speed_m_s,wheel,acceleration_rms_m_s2 and
//     optionally sigma_rel; wheel is 1 or 2. The model is the case at operating point `speed`
//     with that running speed (roughness excitation of the case, incl. roughness_level_offset_db).
//   Named case outputs (kind outputs): header output,pads,value and optionally sigma_rel; output is
//     a CaseOutput name (caseOutputs(), e.g. traction_force_rms_n), pads elastic or rigid, value > 0
//     in the output's unit. Each row is evaluated by a CaseEvaluator on the case itself (its
//     operating point, excitation and damping) with that pads preset; fitted on a log scale.
//
// Residuals (weighted, dimensionless): magnitudes and RMS/outputs on a log scale, (ln|model| - ln|meas|)/sigma_rel;
// phases as the wrapped difference (model - meas, in (-pi, pi]) / sigma_phase; natural
// frequencies (model - meas) / sigma_hz.
//
// Models per kind (all from the trial case c, t = parameterTable(c)):
//   rail, rail-elastic, rail-rigid   railReceptance(TrackParameters::fromTable(t, pads,
//        c.track_damping), w): the case's pads or the named preset, hysteretic or viscous as the
//        case says (viscous coefficients matched to the loss factors at the preset's
//        anti-resonance, track.hpp: with viscous damping the loss-factor keys parametrise c,
//        unless the optional keys track.pad_damping_<preset> / track.ballast_damping give c
//        directly; they may be freed with viscous damping only, start at the matched value
//        when the set lacks them, and are added to the fitted table with provenance fit).
//   torsion-wheel1|wheel2|crown      theta/C, torque at the crown, rigid + c.elastic_modes elastic
//        modes with the modal damping ratio wheelset.modal_damping_ratio (TorsionModel).
//   bending-sym|anti-wheel1|wheel2   w/Q at the wheel, Q1 = Q2 (sym) or Q1 = -Q2 (anti), free
//        wheelset without axle boxes, rigid + c.elastic_modes elastic modes (BendingModel).
//   frequencies                      see naturalFrequencyQuantities().
//   axle-box                         CaseEvaluator output axle_box_acceleration_wheel<j>_rms_m_s2.
//   outputs                          CaseEvaluator outputs of the case with the row's pads (one
//        evaluation per preset, all of its rows together; one evaluator per thread, reused).
//
// Parallelism: the points of one Jacobian batch are spread with parallelFor (options.threads,
// 0 = all cores), one point per slot, so results do not depend on the thread count. A point whose
// model throws is a failed evaluation carrying the exception's message.

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/optimiser/least_squares.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset::optimiser {

enum class MeasurementKind {
  kRailReceptance, kTorsionReceptance, kBendingReceptance, kNaturalFrequencies, kAxleBoxAcceleration, kCaseOutputs
};

/// The quantity of a frequency-response file: H = receptance X/F, mobility i w H, accelerance -w^2 H.
enum class FrfQuantity { kReceptance, kMobility, kAccelerance };

/// What a KIND name (as in --measurement KIND=FILE) selects.
struct MeasurementSpec {
  MeasurementKind kind = MeasurementKind::kRailReceptance;
  std::optional<PadPreset> pads;  // rail: the named preset; nullopt = the case's pads
  std::string probe;              // torsion: wheel1 | wheel2 | crown; bending: wheel1 | wheel2
  bool antisymmetric = false;     // bending: Q1 = -Q2
};
/// rail, rail-elastic, rail-rigid, torsion-wheel1, torsion-wheel2, torsion-crown,
/// bending-sym-wheel1, bending-sym-wheel2, bending-anti-wheel1, bending-anti-wheel2,
/// frequencies, axle-box, outputs.
const std::vector<std::string>& measurementKindNames();
/// ValidationError naming `field` and listing the kinds otherwise.
MeasurementSpec parseMeasurementKind(const std::string& kind, const std::string& field = "measurement kind");

/// Quantity names of a natural-frequency file (Hz):
///   torsion_1, torsion_2              elastic torsion modes of the wheelset (TorsionModel)
///   bending_1, bending_2              elastic bending modes, wheels and crown only
///   bending_axle_boxes_1, _2          the same with the axle-box masses
///   then, for the case's pads (no suffix) or a preset (suffix _elastic / _rigid):
///   bogie_bounce, bogie_roll, wheelset_on_track   peaks of the vertical FRFs, located as in
///        vertical_characteristics.hpp but refined to kLocatedFrequencyToleranceHz
///   rail_antiresonance                minimum of |alpha_r| between its cut-on peaks (located)
///   sleeper_antiresonance             sqrt((s_p + s_b)/m_s)/2pi (closed form)
///   rail_cut_on_lower, rail_cut_on_upper   the two cut-on frequencies (closed form)
const std::vector<std::string>& naturalFrequencyQuantities();
/// Peaks and minima located on FRFs are refined to this (Hz): far below the finite-difference
/// perturbation they must resolve (f * fd step ~ 1e-2 Hz at the automatic step for them).
inline constexpr double kLocatedFrequencyToleranceHz = 1e-7;

struct FrfPoint {
  double frequency_hz = 0;
  double magnitude = 0;      // > 0, in the file's unit
  double phase_rad = 0;      // used when the file has phase_rad
  double sigma_rel = 0;      // > 0
  double sigma_phase_rad = 0;
  int line = 0;
};
struct FrequencyTarget {
  std::string quantity;
  double value_hz = 0, sigma_hz = 0;
  int line = 0;
};
struct AccelerationTarget {
  double speed_m_s = 0;
  int wheel = 1;
  double rms_m_s2 = 0, sigma_rel = 0;
  int line = 0;
};
/// One row of an outputs file: a named case output with a pads preset.
struct OutputTarget {
  std::string output;  // a CaseOutput name, e.g. "traction_force_rms_n"
  PadPreset pads = PadPreset::kRigid;
  double value = 0, sigma_rel = 0;
  int line = 0;
};

/// One parsed measurement file.
struct Measurement {
  std::string kind;         // as given, e.g. "rail-elastic"
  MeasurementSpec spec;
  std::string origin;       // the file, for messages and the residual table
  std::string description;  // its '#' lines, joined with '\n'
  FrfQuantity quantity = FrfQuantity::kReceptance;  // frequency responses only
  std::string magnitude_column;                     // e.g. "mobility_m_per_n_s"
  bool has_phase = false;
  std::vector<FrfPoint> frf;
  std::vector<FrequencyTarget> frequencies;
  std::vector<AccelerationTarget> accelerations;
  std::vector<OutputTarget> outputs;
  /// Weighted residuals this measurement contributes (magnitude [+ phase] per FRF point, one per
  /// frequency, RMS or output row).
  std::size_t residualCount() const;
};

/// Parses the text of a measurement file. `default_sigma_rel` (> 0) fills a missing sigma_rel.
Measurement parseMeasurement(std::string_view text, const std::string& kind, const std::string& origin,
                             double default_sigma_rel = 0.05);

/// The model's counterpart of each row of a measurement at case c: FRF rows carry the complex
/// value in the file's quantity and unit; frequency and RMS rows carry their value (real part).
/// Throws (ValidationError, ConvergenceError) when the case cannot be evaluated.
std::vector<Complex> predict(const AnalysisCase& c, const Measurement& m);

/// A free parameter: a parameter-file key or a numeric case field (AnalysisCase::numericFields()).
/// Unset bounds take defaults from the start value s (the case's value of the name):
///   s > 0: [s/10, 10 s], fitted in log space; s <= 0: unbounded, linear.
///   The upper default is capped at 2 for loss factors (TrackParameters::kMaxLossFactor) and at
///   0.99 for damping degrees and ratios; roughness_level_offset_db defaults to [-60, 60] dB.
/// log_scale unset: log space when the lower bound is > 0.
struct FreeParameter {
  std::string name;
  std::optional<double> lower, upper;
  std::optional<bool> log_scale;
  std::string field = "--free";  ///< the option that gave it, as its user typed it (errors name it)
};
/// "KEY" or "KEY=LO:HI" (either bound may be empty: "KEY=:HI"); ValidationError naming `field`.
FreeParameter parseFreeParameter(const std::string& text, const std::string& field = "--free");
/// Each free parameter resolved against `base` as identify() does (a numeric case field or a
/// key of the parameter set, named once, continuous, its start inside its bounds), without a
/// fit: ValidationError naming the parameter's field and its key.
void validateFreeParameters(const AnalysisCase& base, const std::vector<FreeParameter>& free);

struct IdentificationOptions {
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1;  ///< weighted-residual size where the robust loss bends
  int threads = 0;        ///< 0: all cores
  int max_iterations = 50;
  /// Relative finite-difference step (internal space). Unset: 6e-6 (closed-form and exact models,
  /// accurate to round-off), or 1e-3 when a located frequency (peak or anti-resonance found by a
  /// search) is fitted: its location noise (~1e-6 Hz) needs a larger step.
  std::optional<double> fd_relative_step;
  double default_sigma_rel = 0.05;  ///< for files without sigma_rel
  /// Called after every iteration; return false to cancel.
  std::function<bool(const FitProgress&)> progress;
  void validate() const;
};

struct IdentifiedParameter {
  std::string name;
  double start = 0, lower = 0, upper = 0;
  bool log_scale = false;
  double value = 0;    ///< the fitted value (for an unidentifiable one: where the fit left it)
  double std_dev = 0;  ///< NaN when not identifiable (or no residual degrees of freedom)
  bool identifiable = false;
  bool at_bound = false;
};

/// One row of the residual table, at the fitted case.
struct ResidualRow {
  std::string measurement;  // kind:file
  std::string quantity;     // e.g. "ln|mobility_m_per_n_s|", "phase_rad", "torsion_1", "axle_box_wheel1_rms",
                            // "traction_force_rms_n (rigid pads)"
  double frequency_hz = 0;  // FRF rows: the frequency; frequency rows: the measured value; RMS: NaN
  double speed_m_s = 0;     // axle-box rows; NaN otherwise
  double measured = 0;      // in the file's unit (magnitude, phase, Hz, m/s^2)
  double model = 0;
  double residual = 0;      // weighted, as fitted
};

struct IdentificationResult {
  FitStatus status = FitStatus::kFailed;
  std::string message;
  std::vector<IdentifiedParameter> parameters;
  Eigen::MatrixXd covariance;   // natural units; NaN rows/columns for unidentifiable parameters
  Eigen::MatrixXd correlation;
  std::vector<ResidualRow> residuals;
  std::size_t residual_count = 0;
  double initial_cost = 0, cost = 0;  // 1/2 sum rho(r^2) of the weighted residuals
  std::vector<double> cost_history;
  std::vector<double> singular_values;
  int iterations = 0, evaluations = 0;
  double seconds = 0;
  /// The base case with the identifiable parameters at their fitted values (unidentifiable ones
  /// keep their start: their value is not an estimate). The residual table is computed here.
  AnalysisCase fitted_case;
  /// parameterTable(fitted_case), and the provenance to write for it: "fit" for each
  /// identifiable free parameter that is (or sets) a parameter-file key.
  ParameterTable fitted_table;
  std::map<std::string, std::string> fitted_sources;
  /// With viscous track damping: the viscous coefficients the fitted loss factors stand for,
  /// "<preset>.pad_damping_ns_m2" and "<preset>.ballast_damping_ns_m2" per rail preset measured.
  std::map<std::string, double> derived;
};

/// Fits `free` to `data`, starting from `base` (validated). ValidationError for bad input (an
/// unknown name, a repeated one, a start outside its bounds, no data, bad options).
IdentificationResult identify(const AnalysisCase& base, const std::vector<Measurement>& data,
                              const std::vector<FreeParameter>& free, const IdentificationOptions& options);

}  // namespace wheelset::optimiser
