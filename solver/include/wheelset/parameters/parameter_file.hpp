#pragma once
// Whole-file validation of a parameter set: every model's parameters are read (and so
// validated), and a key no model reads is an error, so that a misspelt key in a user's file
// is reported instead of silently ignored.

#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

/// Reads every parameter struct from t (all pad presets and rail conditions). Throws
/// ValidationError naming the file, line and key of the first key no model reads (keys that
/// only document another value, like track.sleeper_spacing, are accepted).
void validateParameterFile(const ParameterTable& t);

}  // namespace wheelset
