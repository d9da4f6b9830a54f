#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/wheelset/torsion_model.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

nlohmann::json modeJson(int index, const ChainMode& m, nlohmann::json extra) {
  nlohmann::json j = {{"index", index}, {"kind", m.rigid ? "rigid" : "elastic"}, {"frequency_hz", m.frequencyHz()}};
  j.update(extra);
  return j;
}

}  // namespace

int runModes(const std::vector<std::string>& argv) {
  const Args a(argv, {"params", "wear", "crown-position", "modes"}, {"json", "axle-boxes"});
  const ParameterTable t = loadTable(a);
  const WheelsetParameters p = loadWheelset(a, t);
  const int n = a.integer("modes", 2);
  require(n >= 1 && n <= 20, "--modes", n, "1 <= --modes <= 20");

  const TorsionModel torsion(p);
  const auto tm = torsion.modes(n);
  const BendingModel bending(p, a.flag("axle-boxes"));
  const auto bm = bending.modes(n);
  // The published figures are for new wheels with the thesis's crown position.
  const WheelsetParameters ref = WheelsetParameters::fromTable(t);
  const bool comparable = p.wear == WearState::kNew && p.crown_position_m == ref.crown_position_m;
  const double torsion_pub[] = {published::kTorsionFirstHz, published::kTorsionSecondHz};
  const double bending_pub[] = {published::kBendingSymmetricHz, published::kBendingAntisymmetricHz};

  nlohmann::json j = {{"wheelset", describeWheelset(p, t)}, {"method", "exact (dynamic stiffness, Wittrick-Williams)"}};
  j["torsion"]["modes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < tm.size(); ++i) {
    nlohmann::json extra = {{"shape_rad", {{"wheel1", torsion.chain().modeState(tm[i], p.wheel1Position())[0]},
                                           {"wheel2", torsion.chain().modeState(tm[i], p.wheel2Position())[0]},
                                           {"crown", torsion.chain().modeState(tm[i], p.crown_position_m)[0]}}}};
    if (comparable && i >= 1 && i <= 2) {
      extra["published_hz"] = torsion_pub[i - 1];
      extra["deviation_percent"] = deviationPercent(tm[i].frequencyHz(), torsion_pub[i - 1]);
    }
    j["torsion"]["modes"].push_back(modeJson(static_cast<int>(i), tm[i], extra));
  }
  j["bending"]["axle_boxes"] = a.flag("axle-boxes");
  j["bending"]["modes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < bm.size(); ++i) {
    nlohmann::json extra = {{"symmetry_index", bending.symmetryIndex(bm[i])}};
    if (comparable && i >= 2 && i <= 3) {
      extra["published_hz"] = bending_pub[i - 2];
      extra["deviation_percent"] = deviationPercent(bm[i].frequencyHz(), bending_pub[i - 2]);
    }
    j["bending"]["modes"].push_back(modeJson(static_cast<int>(i), bm[i], extra));
  }

  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::printf("Wheelset: %s, wear %s (R = %.3f m, J_xr = %.1f kg m^2), crown at b = %.3f m\n", t.origin().c_str(),
              std::string(toString(p.wear)).c_str(), p.wheelRadius(), p.wheelAxialInertia(), p.crown_position_m);
  for (const char* model : {"torsion", "bending"}) {
    std::printf("%s natural frequencies (exact)%s:\n", model,
                std::string(model) == "bending" && a.flag("axle-boxes") ? ", with axle boxes" : "");
    for (const auto& m : j[model]["modes"]) {
      std::printf("  mode %d  %-7s %9.3f Hz", m["index"].get<int>(), m["kind"].get<std::string>().c_str(),
                  m["frequency_hz"].get<double>());
      if (m.contains("symmetry_index")) std::printf("  symmetry %+.2f", m["symmetry_index"].get<double>());
      if (m.contains("published_hz"))
        std::printf("  published %.1f Hz (%+.2f %%)", m["published_hz"].get<double>(), m["deviation_percent"].get<double>());
      std::printf("\n");
    }
  }
  return 0;
}

}  // namespace wheelset::cli
