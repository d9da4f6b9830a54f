#pragma once
// Writer of a parameter file in the format ParameterTable::parse reads
// (solver/data/lema_reference.csv): '#' comment lines, the header "key,value,unit,source,meaning",
// one row per key in the order of the source file (its line numbers), values in the shortest
// form that reads back to the same double (inf as "inf"). Parsing the text gives back every
// value, unit, source and meaning exactly.

#include <map>
#include <string>
#include <vector>

#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

/// The table as parameter-file text. `comments` become '#' lines before the header (a line
/// break inside one starts another '#' line). `sources` replaces the provenance of the keys it
/// names (e.g. "fit" for fitted keys); each must be a key of t and a provenance the reader
/// accepts (ValidationError otherwise).
std::string formatParameterFile(const ParameterTable& t, const std::vector<std::string>& comments = {},
                                const std::map<std::string, std::string>& sources = {});

}  // namespace wheelset
