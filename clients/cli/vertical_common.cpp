#include "vertical_common.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::vector<PadPreset> padPresets(const Args& a) {
  const std::string p = a.text("pads", "both");
  if (p == "both") return {PadPreset::kRigid, PadPreset::kElastic};
  if (p != "elastic" && p != "rigid") throw ValidationError("--pads", "'" + p + "'", "--pads is one of elastic, rigid, both");
  return {parsePadPreset(p, "--pads")};
}

}  // namespace wheelset::cli
