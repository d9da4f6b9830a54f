#pragma once
// Options and helpers shared by the subcommands of the `wheelset` program.

#include <complex>
#include <nlohmann/json.hpp>
#include <string>

#include "args.hpp"
#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/wheelset/receptance.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset::cli {

/// --params FILE (default: the embedded reference set).
ParameterTable loadTable(const Args& a);
/// Wheelset parameters from the table with --wear and --crown-position applied, validated.
WheelsetParameters loadWheelset(const Args& a, const ParameterTable& t);
nlohmann::json describeWheelset(const WheelsetParameters& p, const ParameterTable& t);

/// Writes a receptance table as CSV: frequency_hz, then <name>_amplitude_<unit>, <name>_phase_rad.
void writeReceptanceCsv(const std::string& path, const ReceptanceTable& t, const std::string& unit);
nlohmann::json receptanceJson(const ReceptanceTable& t, const std::string& unit);

/// The path --out-dir DIR / name (default DIR: .), creating DIR.
std::string outputFile(const Args& a, const std::string& name);

/// Relative deviation in per cent.
inline double deviationPercent(double value, double reference) { return 100.0 * (value - reference) / reference; }

}  // namespace wheelset::cli
