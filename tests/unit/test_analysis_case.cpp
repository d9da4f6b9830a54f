// The analysis case: JSON round trip, field-naming validation, numeric fields by name, every
// operating-point kind at its defining condition, and the evaluator (only what the outputs
// need, vertical loads reused when only drive fields change, the same numbers as the models
// assembled by hand).

#include <gtest/gtest.h>

#include <cmath>

#include "rejected_field.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

AnalysisCase quickCase() {
  AnalysisCase c;
  c.line_spacing_hz = 0.5;  // fewer load lines: these checks do not depend on the grid
  return c;
}

TEST(AnalysisCase, JsonRoundTripKeepsEveryField) {
  AnalysisCase c;
  c.overrides["track.rigid.pad_stiffness"] = 1.2e9;
  c.wear = WearState::kWorn;
  c.crown_position_m = 1.0;
  c.pads = PadPreset::kElastic;
  c.track_damping = TrackDamping::kViscous;
  c.roughness_level_offset_db = -3;
  c.seed = 42;
  c.guidance_stiffness_n_m = 3e7;
  c.motor = MotorModel::kCircuit;
  c.stator_resistance_ratio = 0.1;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 1.5;
  const AnalysisCase back = AnalysisCase::fromJson(nlohmann::json::parse(c.toJson().dump()));
  EXPECT_EQ(back.toJson(), c.toJson());
  EXPECT_EQ(back.seed, 42u);
  EXPECT_EQ(*back.creepage_ratio, 1.5);
}

TEST(AnalysisCase, BadInputNamesTheField) {
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"padz", "rigid"}}); }), "case.padz");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"pads", "soft"}}); }), "case.pads");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"seed", -1}}); }), "case.seed");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"guidance_stiffness_n_m", "stiff"}}); }),
            "case.guidance_stiffness_n_m");
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kSpeed;
  EXPECT_EQ(rejectedField([&] { c.validate(); }), "case.speed_m_s");  // speed missing
  c.speed_m_s = 20.0;
  c.creepage_ratio = 1.0;
  EXPECT_EQ(rejectedField([&] { c.validate(); }), "case.creepage_ratio");  // does not apply
  AnalysisCase d;
  d.coupling_damping_degree = std::nan("");
  EXPECT_EQ(rejectedField([&] { d.validate(); }), "case.coupling_damping_degree");
  AnalysisCase e;
  e.duration_s = 3.0;  // shorter than the 4 s transient
  EXPECT_EQ(rejectedField([&] { e.validate(); }), "case.duration_s");
  AnalysisCase f;
  f.overrides["no.such_key"] = 1.0;
  EXPECT_EQ(rejectedField([&] { parameterTable(f); }), "case.overrides.no.such_key");
}

// Fuzz findings (tests/fuzz; the inputs are also in tests/fuzz/regressions/case_parser).
TEST(AnalysisCase, JsonFormIsVersionedAndAnotherVersionIsRefusedByName) {
  const nlohmann::json j = AnalysisCase{}.toJson();
  EXPECT_EQ(j.at("case_version"), kCaseJsonVersion);
  // Without the field: the current form (every case file written before it existed).
  nlohmann::json old = j;
  old.erase("case_version");
  old["pads"] = "elastic";
  EXPECT_EQ(AnalysisCase::fromJson(old).pads, PadPreset::kElastic);
  for (const nlohmann::json& bad : {nlohmann::json(kCaseJsonVersion + 1), nlohmann::json("1"), nlohmann::json(1.5)}) {
    nlohmann::json v = j;
    v["case_version"] = bad;
    try {
      (void)AnalysisCase::fromJson(v);
      ADD_FAILURE() << "accepted case_version " << bad.dump();
    } catch (const ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find("case.case_version"), std::string::npos) << e.what();
    }
  }
}

TEST(AnalysisCase, JsonTextThatIsNotJsonIsAValidationError) {
  // A number beyond double's range made the JSON parser throw out_of_range, not parse_error:
  // `wheelset --case` reported it as an internal error (exit 1) instead of bad input.
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJsonText("61e308"); }), "case");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJsonText(R"({"speed_m_s": 1e400})"); }), "case");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJsonText("{"); }), "case");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJsonText(R"({"pads": "soft"})"); }), "case.pads");
  EXPECT_EQ(AnalysisCase::fromJsonText(AnalysisCase{}.toJson().dump()).toJson(), AnalysisCase{}.toJson());
}

TEST(AnalysisCase, ErrorMessagesAreUtf8) {
  // The parser quotes the bytes it last read (here a lone 0xEF), and a value's excerpt was cut
  // at 40 bytes, inside a two-byte character: messages that JSON output cannot carry.
  auto message = [](const std::string& text) {
    try {
      AnalysisCase::fromJsonText(text);
    } catch (const ValidationError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string accents;
  for (int i = 0; i < 30; ++i) accents += "\xc3\xa9";
  for (const std::string& text : {std::string("\xef"), "{\"padz\": \"" + accents + "\"}"}) {
    const std::string m = message(text);
    ASSERT_FALSE(m.empty());
    EXPECT_NO_THROW((void)nlohmann::json(m).dump()) << m;
  }
  EXPECT_NE(message("{\"padz\": \"" + accents + "\"}").find("case.padz = \"\\u00e9"), std::string::npos);
}

TEST(AnalysisCase, ElasticModesBeyondIntAreRejectedBeforeTheCast) {
  // 1e300 was cast to int before the range check: undefined behaviour (UBSan in the fuzz build).
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"elastic_modes", 1e300}}); }), "case.elastic_modes");
  EXPECT_EQ(rejectedField([] { AnalysisCase::fromJson({{"elastic_modes", 3e9}}); }), "case.elastic_modes");
  EXPECT_EQ(AnalysisCase::fromJson({{"elastic_modes", 10.0}}).elastic_modes, 10);
}

TEST(AnalysisCase, SeedByNameIsAnIntegerBelow2To64) {
  // set("seed", 1e300) (a study or design variable) cast it to uint64: undefined behaviour.
  AnalysisCase c;
  EXPECT_EQ(rejectedField([&] { c.set("seed", 1e300); }), "case.seed");
  EXPECT_EQ(rejectedField([&] { c.set("seed", 0x1p64); }), "case.seed");
  EXPECT_EQ(rejectedField([&] { c.set("seed", 2.5); }), "case.seed");
  c.set("seed", 0x1p63);
  EXPECT_EQ(c.seed, std::uint64_t{1} << 63);
}

TEST(AnalysisCase, NumericFieldsAndParameterKeysBySameName) {
  AnalysisCase c;
  c.set("guidance_stiffness_n_m", 4e7);
  EXPECT_EQ(*c.guidance_stiffness_n_m, 4e7);
  c.set("drive.rotor_inertia", 13.0);  // a parameter-file key becomes an override
  EXPECT_EQ(c.overrides.at("drive.rotor_inertia"), 13.0);
  EXPECT_EQ(c.get("drive.rotor_inertia"), 13.0);
  // Unset optional fields read through to the parameter set.
  EXPECT_EQ(c.get("coupling_damping_degree"), ParameterTable::reference().entry("drive.coupling_damping_degree").value);
  EXPECT_EQ(rejectedField([&] { c.set("no_such_field", 1.0); }), "no_such_field");
}

TEST(AnalysisCase, EveryOperatingPointMeetsItsDefinition) {
  CaseEvaluator ev;
  const std::vector<CaseOutput> out = {CaseOutput::kStationaryCreepage, CaseOutput::kSpeed, CaseOutput::kStaticFriction};
  // Creepage ratio: the regime sits at kappa times the adhesion-limit creepage.
  AnalysisCase k = quickCase();
  k.operating_point = OperatingPointKind::kCreepageRatio;
  k.creepage_ratio = 1.5;
  k.static_friction = 0.4;
  const CaseEvaluation ek = ev.evaluate(k, out);
  const DriveModel mk = DriveModel::reference(RailCondition::kDry, 0.4);
  const double s_adh = mk.creep().requireAdhesionLimit(ek.speed_m_s, mk.staticLoad()).creepage;
  constexpr double kRootRelTol = 1e-9;  // speed and creepage roots to ~1e-13; regimes balanced to 1e-15
  EXPECT_NEAR(ek.regime.creepage / (1.5 * s_adh), 1.0, kRootRelTol);
  EXPECT_FALSE(ek.regime.ascending);
  // Nominal torque: the creep forces carry the nominal torque on the ascending branch.
  AnalysisCase n = quickCase();
  n.operating_point = OperatingPointKind::kNominalTorque;
  const CaseEvaluation en = ev.evaluate(n, out);
  EXPECT_EQ(en.static_friction, 0.55);
  EXPECT_TRUE(en.regime.ascending);
  EXPECT_NEAR(en.regime.wheelset_torque_nm / mk.motor().parameters().nominal_wheelset_torque_nm, 1.0, kRootRelTol);
  // Speed: the given speed, lowest-creepage regime.
  AnalysisCase v = quickCase();
  v.operating_point = OperatingPointKind::kSpeed;
  v.speed_m_s = 19.0;
  EXPECT_EQ(ev.evaluate(v, out).speed_m_s, 19.0);
}

TEST(CaseEvaluator, SameNumbersAsTheModelsAssembledByHand) {
  // The evaluator's linearised RMS against linearForcedResponse on assembleCase's models.
  AnalysisCase c = quickCase();
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(c, {CaseOutput::kTractionForceRms, CaseOutput::kContactForceWheel1Rms});
  const CaseModels m = assembleCase(c);
  const LinearForcedResponse lin = linearForcedResponse(m.model, m.regime, m.loads);
  EXPECT_EQ(e.values.at("traction_force_rms_n"), lin.rms[0]);
  EXPECT_EQ(e.values.at("contact_force_wheel1_rms_n"), m.loads.rms(VerticalOutput::kContactForce, 0));
  // And the adhesion-limit shorthand builds the same case.
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;
  const AdhesionLimitCase a = adhesionLimitCase(ao);
  EXPECT_EQ(a.regime.creepage, e.regime.creepage);
}

TEST(CaseEvaluator, CouplingTorqueOutputsAreAppendedAndAgreeLinearisedAndTimeDomain) {
  // As ForcedResponse.LinearisedAndTimeDomainAgreeAtFullExcitation (test_drive.cpp), the bound for
  // every drive output, motor torque included: the creep force's nonlinearity at the full
  // reference excitation moves the RMS by at most 0.3 %.
  constexpr double kFullExcitationRelTol = 3e-3;
  // Appended: the indices of the existing outputs (studies, the server's store) do not move.
  EXPECT_EQ(static_cast<int>(CaseOutput::kSpeed), 18);
  EXPECT_EQ(static_cast<int>(CaseOutput::kCouplingTorqueRms), 19);
  EXPECT_EQ(caseOutputs().size(), static_cast<std::size_t>(kCaseOutputCount));
  EXPECT_EQ(parseCaseOutput("coupling_torque_rms_nm"), CaseOutput::kCouplingTorqueRms);
  EXPECT_EQ(parseCaseOutput("coupling_torque_rms_time_nm"), CaseOutput::kCouplingTorqueRmsTime);
  CaseEvaluator ev;
  const AnalysisCase c;  // the reference case: 26 s record rounded up to 28 s, as in test_drive
  const CaseEvaluation e = ev.evaluate(c, {CaseOutput::kCouplingTorqueRms, CaseOutput::kCouplingTorqueRmsTime,
                                           CaseOutput::kMotorTorqueRms});
  const double lin = e.values.at("coupling_torque_rms_nm"), time = e.values.at("coupling_torque_rms_time_nm");
  EXPECT_EQ(lin, e.linear->rms[kCouplingTorqueChannel]);
  EXPECT_NEAR(time / lin, 1.0, kFullExcitationRelTol);
  // A reading of its own: the coupling torque is not the motor torque.
  EXPECT_NE(lin, e.values.at("motor_torque_rms_nm"));
}

TEST(CaseEvaluator, StaticGuidanceDeflectionIsTheRegimesReboundBalance) {
  // Two routes: the fixed point's rebound displacement (the regime's solve of
  // m_w x'' = F_1 + F_2 - 2 k_y x) against the closed form 2F / (2 k_y); both from double
  // arithmetic on the same forces.
  constexpr double kBalanceRelTol = 1e-12;
  EXPECT_EQ(static_cast<int>(CaseOutput::kStaticGuidanceDeflection), 22);  // appended
  CaseEvaluator ev;
  double first_traction = 0;
  for (const double k_y : {5e6, 20e6, 60e6}) {
    AnalysisCase c;
    c.guidance_stiffness_n_m = k_y;
    const CaseEvaluation e = ev.evaluate(c, {CaseOutput::kStaticTractionForce, CaseOutput::kStaticGuidanceDeflection});
    const double traction = e.values.at("static_traction_force_n");
    EXPECT_NEAR(e.values.at("static_guidance_deflection_m"), traction / (2 * k_y), kBalanceRelTol * traction / k_y);
    // The stiffness does not move the force balance: the adhesion limit carries the nominal torque.
    if (first_traction == 0) first_traction = traction;
    EXPECT_NEAR(traction, first_traction, kBalanceRelTol * traction);
    EXPECT_GT(traction, 0);
  }
}

TEST(CaseEvaluator, ComputesOnlyWhatTheOutputsNeedAndReusesTheLoads) {
  CaseEvaluator ev;
  AnalysisCase c = quickCase();
  const CaseEvaluation s = ev.evaluate(c, {CaseOutput::kStabilityMargin});
  EXPECT_FALSE(s.linear.has_value());
  EXPECT_FALSE(s.time.has_value());
  EXPECT_EQ(ev.verticalComputations(), 0);
  const CaseEvaluation first = ev.evaluate(c, {CaseOutput::kTractionForceRms});
  c.guidance_stiffness_n_m = 4e7;  // drive only: the loads are reused
  c.coupling_damping_degree = 0.2;
  const CaseEvaluation second = ev.evaluate(c, {CaseOutput::kTractionForceRms});
  EXPECT_EQ(ev.verticalComputations(), 1);
  EXPECT_EQ(ev.verticalReuses(), 1);
  EXPECT_NE(first.values.at("traction_force_rms_n"), second.values.at("traction_force_rms_n"));
  // Reuse changes nothing: a fresh evaluator gives the same bits.
  CaseEvaluator fresh;
  EXPECT_EQ(fresh.evaluate(c, {CaseOutput::kTractionForceRms}).values, second.values);
  c.crown_position_m = 1.0;  // the wheelset changes: new loads
  ev.evaluate(c, {CaseOutput::kTractionForceRms});
  EXPECT_EQ(ev.verticalComputations(), 2);
}

TEST(CaseEvaluator, KeptExcitationAndContactOnlyLoadsChangeNoBit) {
  // The evaluator keeps the roughness phasors across design points and computes the contact
  // forces alone unless an axle-box output is asked for: neither may change a result.
  const std::vector<CaseOutput> traction = {CaseOutput::kTractionForceRms, CaseOutput::kContactForceWheel1Rms};
  CaseEvaluator ev;
  AnalysisCase c = quickCase();
  const auto first = ev.evaluate(c, traction).values;
  c.seed = 9;  // another excitation: new phasors, new loads
  const auto reseeded = ev.evaluate(c, traction).values;
  EXPECT_NE(first.at("contact_force_wheel1_rms_n"), reseeded.at("contact_force_wheel1_rms_n"));
  EXPECT_EQ(CaseEvaluator().evaluate(c, traction).values, reseeded);
  c.crown_position_m = 0.9;  // another wheelset, the same excitation
  const auto moved = ev.evaluate(c, traction).values;
  EXPECT_EQ(CaseEvaluator().evaluate(c, traction).values, moved);
  // Every vertical output (axle boxes too): the same traction and contact force, bit for bit.
  const auto full = ev.evaluate(c, {CaseOutput::kTractionForceRms, CaseOutput::kContactForceWheel1Rms,
                                    CaseOutput::kAxleBoxAccelerationWheel1Rms})
                        .values;
  EXPECT_EQ(full.at("traction_force_rms_n"), moved.at("traction_force_rms_n"));
  EXPECT_EQ(full.at("contact_force_wheel1_rms_n"), moved.at("contact_force_wheel1_rms_n"));
  EXPECT_GT(full.at("axle_box_acceleration_wheel1_rms_m_s2"), 0.0);
}

TEST(CaseEvaluator, StiffGuidanceRaisesTheReboundFrequency) {
  // Rebound ~ sqrt(2 k_y / m_w): four times the stiffness, about twice the frequency (the creep
  // and damping terms shift it by a few per cent).
  CaseEvaluator ev;
  AnalysisCase c = quickCase();
  c.guidance_stiffness_n_m = 15e6;
  const double f1 = ev.evaluate(c, {CaseOutput::kReboundFrequency}).values.at("rebound_frequency_hz");
  c.guidance_stiffness_n_m = 60e6;
  const double f4 = ev.evaluate(c, {CaseOutput::kReboundFrequency}).values.at("rebound_frequency_hz");
  constexpr double kSqrtLawTol = 0.05;  // creep slope and damping perturb the undamped law
  EXPECT_NEAR(f4 / f1, 2.0, 2.0 * kSqrtLawTol);
}

}  // namespace
}  // namespace wheelset
