// Writes the seed corpora (tests/fuzz/corpus): a few small valid inputs per target, so that the
// fuzzer starts from accepted requests rather than from nothing. Run by hand after a change of
// the case or of the proto: fuzz_write_seeds tests/fuzz/corpus
#include <filesystem>
#include <fstream>
#include <iostream>

#include "request_kinds.hpp"
#include "wheelset/case/analysis_case.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace {

namespace fs = std::filesystem;
using wheelset::fuzz::RequestKind;

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << path.string() << " (" << bytes.size() << " bytes)\n";
}

void writeRequest(const fs::path& dir, const char* name, RequestKind kind, const google::protobuf::Message& m) {
  write(dir / name, std::string(1, static_cast<char>(kind)) + m.SerializeAsString());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_write_seeds CORPUS_DIR\n";
    return 2;
  }
  const fs::path cases = fs::path(argv[1]) / "case_parser", requests = fs::path(argv[1]) / "request_validation";
  fs::create_directories(cases);
  fs::create_directories(requests);

  wheelset::AnalysisCase c;
  write(cases / "default.json", c.toJson().dump(1));
  c.operating_point = wheelset::OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 1.5;
  c.overrides["drive.guidance_stiffness"] = 2.5e7;
  c.motor = wheelset::MotorModel::kCircuit;
  c.stator_resistance_ratio = 0.1;
  write(cases / "creepage_ratio.json", c.toJson().dump());
  write(cases / "speed.json", R"({"operating_point": "speed", "speed_m_s": 20, "pads": "elastic", "seed": 7})");

  namespace v1 = wheelset::v1;
  v1::EvaluateRequest e;
  e.mutable_case_()->set_pads(v1::PADS_ELASTIC);
  e.mutable_case_()->set_line_spacing_hz(0.5);
  e.add_outputs("traction_force_rms_n");
  writeRequest(requests, "evaluate.bin", RequestKind::kEvaluate, e);

  v1::BatchEvaluateRequest b;
  b.add_cases()->set_guidance_stiffness_n_m(3e7);
  auto* speed = b.add_cases();
  speed->set_operating_point(v1::OPERATING_POINT_SPEED);
  speed->set_speed_m_s(20);
  (*speed->mutable_overrides())["drive.guidance_stiffness"] = 2.5e7;
  b.add_outputs("stability_margin_per_s");
  b.add_outputs("rebound_frequency_hz");
  writeRequest(requests, "batch.bin", RequestKind::kBatchEvaluate, b);

  v1::StartStudyRequest s;
  s.mutable_base_case()->set_pads(v1::PADS_ELASTIC);
  auto* v = s.add_variables();
  v->set_name("guidance_stiffness_n_m");
  v->set_lower(5e6);
  v->set_upper(6e7);
  v->set_levels(3);
  s.add_outputs("traction_force_rms_n");
  s.set_design(v1::STUDY_DESIGN_LATIN_HYPERCUBE);
  s.set_samples(8);
  writeRequest(requests, "study.bin", RequestKind::kStartStudy, s);
  v->set_name("seed");  // the one integer variable
  v->set_lower(1);
  v->set_upper(4);
  v->set_levels(4);
  s.clear_design();
  s.clear_samples();
  writeRequest(requests, "study_seed.bin", RequestKind::kStartStudy, s);

  v1::StartOptimisationRequest o;
  o.mutable_reference_case_changes()->set_line_spacing_hz(0.5);
  auto* dv = o.add_variables();
  dv->set_name("coupling_damping_degree");
  dv->set_lower(0.01);
  dv->set_upper(0.5);
  dv->set_start(0.1);
  dv = o.add_variables();
  dv->set_name("drive.coupling_frequency");  // a parameter key
  dv->set_lower(20);
  dv->set_upper(40);
  auto* bound = o.add_constraints();
  bound->set_output("stability_margin_per_s");
  bound->set_upper(0);
  o.set_objective("traction_force_rms_n");
  o.set_max_iterations(20);
  writeRequest(requests, "optimisation.bin", RequestKind::kStartOptimisation, o);

  v1::StartForcedRequest f;
  f.mutable_case_()->set_duration_s(3);
  f.mutable_case_()->set_transient_s(1);
  f.add_outputs("traction_force_rms_time_n");
  writeRequest(requests, "forced.bin", RequestKind::kStartForced, f);

  v1::StartAnalysisRequest a;
  a.set_analysis("forces");
  (*a.mutable_request()->mutable_options())["duration"] = "2";
  (*a.mutable_request()->mutable_options())["sample-rate"] = "1000";
  a.mutable_request()->mutable_case_()->set_seed(3);
  writeRequest(requests, "analysis_forces.bin", RequestKind::kStartAnalysis, a);
  a.set_analysis("receptance");
  a.mutable_request()->clear_options();
  (*a.mutable_request()->mutable_options())["points"] = "50";
  (*a.mutable_request()->mutable_options())["fmax"] = "500";
  writeRequest(requests, "analysis_receptance.bin", RequestKind::kStartAnalysis, a);
  return 0;
}
