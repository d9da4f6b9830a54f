#pragma once
// Command-line options -> an AnalysisCase: the only mapping the CLI does. The case itself, its
// validation and its models live in the library (wheelset/case/).

#include <set>
#include <string>

#include "args.hpp"
#include "wheelset/case/analysis_case.hpp"

namespace wheelset::cli {

/// Options that set the drive's case fields (every drive command takes them).
std::set<std::string> driveCaseOptionNames();
/// Those plus the excitation and the time-domain fields (forced, optimise, study).
std::set<std::string> caseOptionNames();
/// Flags that set case fields.
std::set<std::string> caseFlagNames();
/// The case: --case FILE (JSON) if given, else the defaults with `default_point` as operating
/// point; then every option given overrides its field. --speed and --creepage-ratio select
/// their operating point; --operating-point names one explicitly.
/// Without a --speed or --case, operating point speed means the set's nominal speed V_n.
/// `forced_options`: read the excitation and time-domain options too (free-motion and hopf
/// use --duration for their own record).
/// `reserved`: options that the command's analysis reads instead (never case fields).
AnalysisCase caseFromArgs(const Args& a, OperatingPointKind default_point, bool forced_options = true,
                          const std::set<std::string>& reserved = {});
/// Reads a case file (JSON), naming the file in errors.
AnalysisCase loadCaseFile(const std::string& path);

}  // namespace wheelset::cli
