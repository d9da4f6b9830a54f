// Validation at the boundary (server/src/translate.hpp, job_manager.hpp, service.hpp): a bad
// field of a request is an INVALID_ARGUMENT naming the field as the proto message does, its
// value and the rule; a full job queue is RESOURCE_EXHAUSTED and the refused job is not kept,
// a cancelled queued job frees its place; unknown jobs NOT_FOUND, finished ones FAILED_PRECONDITION;
// an identification's measurement files are checked before its job starts, and a cancelled fit
// stops at its next iteration.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include "analysis_translate.hpp"
#include "evaluation.hpp"
#include "job_manager.hpp"
#include "log.hpp"
#include "rpc_error.hpp"
#include "service.hpp"
#include "translate.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/scalar_root.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;
using wheelset::ValidationError;

namespace {

// The status the service would answer for what `f` throws.
template <typename F>
grpc::Status statusOf(F&& f) {
  try {
    f();
  } catch (...) {
    return ws::statusOfCurrentException();
  }
  return grpc::Status::OK;
}

void expectInvalid(const grpc::Status& s, const std::string& field, const std::string& value) {
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_NE(s.error_message().find(field + " = " + value), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("Violated constraint"), std::string::npos) << s.error_message();
}

TEST(RequestValidation, ABadCaseFieldIsInvalidArgumentNamingTheFieldValueAndRule) {
  v1::AnalysisCase c;
  c.set_line_spacing_hz(-0.5);
  expectInvalid(statusOf([&] { ws::toCase(c); }), "case.line_spacing_hz", "-0.5");
  v1::AnalysisCase nan_case;
  nan_case.set_guidance_stiffness_n_m(std::nan(""));
  expectInvalid(statusOf([&] { ws::toCase(nan_case); }), "case.guidance_stiffness_n_m", "nan");
  v1::AnalysisCase inf_case;
  inf_case.set_coupling_damping_degree(INFINITY);
  expectInvalid(statusOf([&] { ws::toCase(inf_case); }), "case.coupling_damping_degree", "inf");
  // A field that does not apply to the operating point.
  v1::AnalysisCase speed;
  speed.set_speed_m_s(20);
  expectInvalid(statusOf([&] { ws::toCase(speed); }), "case.speed_m_s", "20");
  // An unknown enum value (proto3 enums are open) and an unknown override key.
  v1::AnalysisCase bad_enum;
  bad_enum.set_pads(static_cast<v1::Pads>(7));
  expectInvalid(statusOf([&] { ws::toCase(bad_enum); }), "case.pads", "7");
  v1::AnalysisCase bad_key;
  (*bad_key.mutable_overrides())["drive.no_such_key"] = 1.0;
  const auto s = statusOf([&] { ws::toCase(bad_key); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("drive.no_such_key"), std::string::npos) << s.error_message();
  // An override's value is checked by the parameter rules at the boundary, not at evaluation.
  v1::AnalysisCase bad_value;
  (*bad_value.mutable_overrides())["drive.rotor_inertia"] = -1.0;
  expectInvalid(statusOf([&] { ws::toCase(bad_value); }), "drive.rotor_inertia", "-1");
}

TEST(RequestValidation, TheFieldIsNamedByItsPlaceInTheRequest) {
  v1::AnalysisCase c;
  c.set_elastic_modes(11);
  expectInvalid(statusOf([&] { ws::toCase(c, {}, "cases[2]"); }), "cases[2].elastic_modes", "11");
  v1::StartOptimisationRequest r;
  r.mutable_reference_case_changes()->set_max_frequency_hz(0.1);
  r.mutable_reference_case_changes()->set_line_spacing_hz(0.5);
  expectInvalid(statusOf([&] { ws::toDesignProblem(r); }), "reference_case_changes.max_frequency_hz", "0.1");
  v1::StartStudyRequest st;
  st.add_outputs("traction_force_rms_n");
  auto* v = st.add_variables();
  v->set_name("no_such_field");
  v->set_lower(1);
  v->set_upper(2);
  const auto s = statusOf([&] { ws::toStudySpec(st); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("variables[0].name = 'no_such_field'"), std::string::npos) << s.error_message();
}

TEST(RequestValidation, OutputsAreKnownNonEmptyAndUnique) {
  google::protobuf::RepeatedPtrField<std::string> outputs;
  expectInvalid(statusOf([&] { ws::toOutputs(outputs); }), "outputs", "0");
  *outputs.Add() = "traction_force_rms_n";
  *outputs.Add() = "no_such_output";
  expectInvalid(statusOf([&] { ws::toOutputs(outputs); }), "outputs[1]", "'no_such_output'");
  outputs[1] = "traction_force_rms_n";
  expectInvalid(statusOf([&] { ws::toOutputs(outputs); }), "outputs[1]", "'traction_force_rms_n'");
  outputs.RemoveLast();
  EXPECT_TRUE(statusOf([&] { ws::toOutputs(outputs); }).ok());
}

TEST(RequestValidation, OptimisationBoundsAndOptionsAreChecked) {
  v1::StartOptimisationRequest r;
  auto* v = r.add_variables();
  v->set_name("guidance_stiffness_n_m");
  v->set_lower(6e7);
  v->set_upper(5e6);  // lower > upper
  EXPECT_EQ(statusOf([&] { ws::toDesignProblem(r); }).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::StartOptimisationRequest o;
  o.set_max_iterations(-1);
  EXPECT_EQ(statusOf([&] { ws::toDesignOptions(o); }).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::StartOptimisationRequest c;
  c.add_constraints()->set_output("stability_margin_per_s");  // neither bound
  expectInvalid(statusOf([&] { ws::toDesignProblem(c); }), "constraints[0]", "0");
  // The reference problem with changes is valid.
  v1::StartOptimisationRequest ok;
  ok.mutable_reference_case_changes()->set_line_spacing_hz(0.5);
  EXPECT_TRUE(statusOf([&] { ws::toDesignProblem(ok); }).ok());
}

TEST(RequestValidation, StudiesAndOptimisationsNameTheCoexistenceMargins) {
  // The outputs of the bifurcation cost class by name: a study's outputs, an optimisation's
  // objective and constraint, the Pareto front's versus.
  v1::StartStudyRequest study;
  for (const char* name : {"coexistence_margin", "coexistence_margin_coupling", "coexistence_margin_guidance"})
    study.add_outputs(name);
  auto* v = study.add_variables();
  v->set_name("guidance_damping_degree");
  v->set_lower(0.01);
  v->set_upper(0.1);
  const wheelset::optimiser::StudySpec s = ws::toStudySpec(study);
  EXPECT_EQ(s.outputs, (std::vector<wheelset::CaseOutput>{wheelset::CaseOutput::kCoexistenceMargin,
                                                         wheelset::CaseOutput::kCoexistenceMarginCoupling,
                                                         wheelset::CaseOutput::kCoexistenceMarginGuidance}));
  v1::StartOptimisationRequest r;
  r.set_objective("coexistence_margin_coupling");
  auto* c = r.add_constraints();
  c->set_output("coexistence_margin");
  c->set_lower(0.01);
  const wheelset::optimiser::DesignProblem p = ws::toDesignProblem(r);
  EXPECT_EQ(p.objective, wheelset::CaseOutput::kCoexistenceMarginCoupling);
  // The request's bound first, the reference problem's after it (no scenarios given).
  ASSERT_GE(p.constraints.size(), 1u);
  EXPECT_EQ(p.constraints[0].output, wheelset::CaseOutput::kCoexistenceMargin);
  EXPECT_EQ(p.constraints[0].lower, 0.01);
  // A misspelt one is refused naming the field and listing the names.
  r.mutable_constraints(0)->set_output("coexistence_margins");
  expectInvalid(statusOf([&] { ws::toDesignProblem(r); }), "constraints[0].output", "'coexistence_margins'");
}

// Fuzz findings (tests/fuzz; the inputs are also in tests/fuzz/regressions/request_validation).
// A study (one output) or a design problem over one variable `name` in [lower, upper].
v1::StartStudyRequest studyOver(const std::string& name, double lower, double upper) {
  v1::StartStudyRequest r;
  r.add_outputs("efficiency");
  auto* v = r.add_variables();
  v->set_name(name);
  v->set_lower(lower);
  v->set_upper(upper);
  return r;
}
v1::StartOptimisationRequest optimisationOver(const std::string& name, double lower, double upper) {
  v1::StartOptimisationRequest r;
  auto* v = r.add_variables();
  v->set_name(name);
  v->set_lower(lower);
  v->set_upper(upper);
  return r;
}

TEST(RequestValidation, AnUnknownDesignVariableIsNamedAsVariablesName) {
  // The error named the variable's name itself as the field ("couplingWdamping_degree = 0.01").
  const auto r = optimisationOver("couplingWdamping_degree", 0.01, 0.5);
  expectInvalid(statusOf([&] { ws::toDesignProblem(r); }), "variables[0].name", "'couplingWdamping_degree'");
}

TEST(RequestValidation, ASeedVariableHasIntegerBoundsBelow2To64) {
  // A seed bound of 1e300 reached a cast to uint64 (undefined behaviour) and was accepted.
  expectInvalid(statusOf([&] { ws::toStudySpec(studyOver("seed", 1, 1e300)); }), "variables[0].upper", "1e+300");
  EXPECT_TRUE(statusOf([&] { ws::toStudySpec(studyOver("seed", 1, 5)); }).ok());  // 5 levels: 1, 2, ..., 5
  expectInvalid(statusOf([&] { ws::toDesignProblem(optimisationOver("seed", -1, 3)); }), "variables[0].lower", "-1");
}

TEST(RequestValidation, ProblemErrorsNameTheRequestsFieldsNotTheLibrarys) {
  // The library checks a study or a design problem as "study.variables[0].lower",
  // "design.constraints[0].lower": the request has no field "study" or "design".
  const auto s = statusOf([&] { ws::toStudySpec(studyOver("guidance_stiffness_n_m", 6e7, 5e6)); });
  expectInvalid(s, "variables[0].lower", "6e+07");
  EXPECT_EQ(s.error_message().find("study."), std::string::npos) << s.error_message();
  v1::StartOptimisationRequest r;
  auto* c = r.add_constraints();
  c->set_output("stability_margin_per_s");
  c->set_lower(1);
  c->set_upper(0);
  const auto d = statusOf([&] { ws::toDesignProblem(r); });
  expectInvalid(d, "constraints[0].lower", "1");
  EXPECT_EQ(d.error_message().find("design."), std::string::npos) << d.error_message();
}

// Closed-form track frequencies (no search): a fit of them takes milliseconds.
constexpr const char* kFrequencyFile =
    "quantity,value_hz,sigma_hz\nsleeper_antiresonance_elastic,120,2\nrail_cut_on_lower_elastic,160,3\n";

v1::StartAnalysisRequest identifyRequest(const std::string& text) {
  v1::StartAnalysisRequest r;
  r.set_analysis("identify");
  (*r.mutable_request()->mutable_options())["free"] = "track.ballast_stiffness=1e7:1e9,track.pad_stiffness_elastic";
  auto* m = r.mutable_request()->add_measurements();
  m->set_kind("frequencies");
  m->set_origin("lab.csv");
  m->set_text(text);
  return r;
}

TEST(RequestValidation, AnIdentificationsFilesAndOptionsAreCheckedBeforeItsJobStarts) {
  EXPECT_NO_THROW(ws::toAnalysis(identifyRequest(kFrequencyFile)));
  // A bad cell is named by the file's origin and line, as locally.
  expectInvalid(statusOf([&] { ws::toAnalysis(identifyRequest("quantity,value_hz,sigma_hz\nsleeper_antiresonance_elastic,abc,2\n")); }),
                "lab.csv:2 value_hz", "'abc'");
  auto no_files = identifyRequest(kFrequencyFile);
  no_files.mutable_request()->clear_measurements();
  expectInvalid(statusOf([&] { ws::toAnalysis(no_files); }), "request.measurements", "(missing)");
  auto no_kind = identifyRequest(kFrequencyFile);
  no_kind.mutable_request()->mutable_measurements(0)->clear_kind();
  expectInvalid(statusOf([&] { ws::toAnalysis(no_kind); }), "request.measurements[0].kind", "(missing)");
  auto huge = identifyRequest(std::string(wheelset::optimiser::kMaxMeasurementTextBytes + 1, 'x'));
  expectInvalid(statusOf([&] { ws::toAnalysis(huge); }), "request.measurements[0].text",
                std::to_string(wheelset::optimiser::kMaxMeasurementTextBytes + 1) + " bytes");
  auto bad_scale = identifyRequest(kFrequencyFile);
  (*bad_scale.mutable_request()->mutable_options())["loss-scale"] = "-1";
  expectInvalid(statusOf([&] { ws::toAnalysis(bad_scale); }), "request.options.loss-scale", "-1");
  auto no_free = identifyRequest(kFrequencyFile);
  no_free.mutable_request()->mutable_options()->erase("free");
  expectInvalid(statusOf([&] { ws::toAnalysis(no_free); }), "request.options.free", "(missing)");
  // Measurements belong to identify only; calibrate starts from the embedded set, with no case.
  auto track = identifyRequest(kFrequencyFile);
  track.set_analysis("track");
  track.mutable_request()->mutable_options()->clear();
  expectInvalid(statusOf([&] { ws::toAnalysis(track); }), "request.measurements", "1 files");
  v1::StartAnalysisRequest calibrate;
  calibrate.set_analysis("calibrate");
  EXPECT_NO_THROW(ws::toAnalysis(calibrate));
  calibrate.mutable_request()->mutable_case_()->set_seed(3);
  expectInvalid(statusOf([&] { ws::toAnalysis(calibrate); }), "request.case", "(set)");
  calibrate.mutable_request()->clear_case_();
  (*calibrate.mutable_request()->mutable_options())["stage"] = "3";
  expectInvalid(statusOf([&] { ws::toAnalysis(calibrate); }), "request.options.stage", "'3'");
}

// Issue 15: everything checkable is checked before a job is accepted, and named as typed.
TEST(RequestValidation, AnIdentifysUnknownFreeKeyIsRefusedBeforeItsJobNamingTheOptionAndTheKey) {
  auto r = identifyRequest(kFrequencyFile);
  (*r.mutable_request()->mutable_options())["free"] = "track.ballast_stiffness,track.no_such_key";
  const auto s = statusOf([&] { ws::toAnalysis(r); });
  expectInvalid(s, "request.options.free", "'track.no_such_key'");
  // A key the fit cannot take (the seed is an integer) is refused there too.
  (*r.mutable_request()->mutable_options())["free"] = "seed";
  expectInvalid(statusOf([&] { ws::toAnalysis(r); }), "request.options.free seed", "0");
}

TEST(RequestValidation, HopfDegreesMustIncreaseAndAreNamedAsTheRequestsOption) {
  v1::StartAnalysisRequest r;
  r.set_analysis("hopf");
  (*r.mutable_request()->mutable_options())["degrees"] = "0,0.02,0.01";
  expectInvalid(statusOf([&] { ws::toAnalysis(r); }), "request.options.degrees[2]", "0.01");
  (*r.mutable_request()->mutable_options())["degrees"] = "0,1.5";  // not a damping degree
  expectInvalid(statusOf([&] { ws::toAnalysis(r); }), "request.options.degrees[1]", "1.5");
  (*r.mutable_request()->mutable_options())["degrees"] = "0,0.01,0.02";
  EXPECT_TRUE(statusOf([&] { ws::toAnalysis(r); }).ok());
  // The case's operating point too, named by the case's place in the request.
  r.mutable_request()->mutable_case_()->set_operating_point(v1::OPERATING_POINT_NOMINAL_TORQUE);
  expectInvalid(statusOf([&] { ws::toAnalysis(r); }), "request.case.operating_point", "nominal-torque");
}

TEST(RequestValidation, AStudyLevelItsFieldCannotTakeIsRefusedNamingTheLevel) {
  // seed over [1, 3] in 3 levels: 1, 2, 3 are seeds; in 5 levels 1.5 is not. The study used
  // to be accepted and then abort as a whole at run time.
  auto r = studyOver("seed", 1, 3);
  r.mutable_variables(0)->set_levels(3);
  EXPECT_TRUE(statusOf([&] { ws::toStudySpec(r); }).ok());
  r.mutable_variables(0)->set_levels(5);
  expectInvalid(statusOf([&] { ws::toStudySpec(r); }), "variables[0].levels", "1.5");
  // A Latin hypercube samples inside the range: an integer field cannot be one of its variables.
  r.set_design(v1::STUDY_DESIGN_LATIN_HYPERCUBE);
  expectInvalid(statusOf([&] { ws::toStudySpec(r); }), "variables[0].name", "'seed'");
  // A level the case's rules refuse (a crown position of 0 m).
  auto crown = studyOver("crown_position_m", 0, 1);
  expectInvalid(statusOf([&] { ws::toStudySpec(crown); }), "variables[0].levels", "0");
}

TEST(RequestValidation, AMaxFrequencyBeyondTheLineLimitNamesTheCaseFieldNotTheLibrarys) {
  // Accepted, then refused at evaluation as "lines.df = 0.25": now refused at the boundary.
  v1::AnalysisCase c;
  c.set_max_frequency_hz(1e12);
  const auto s = statusOf([&] { ws::toCase(c, {}, "cases[1]"); });
  expectInvalid(s, "cases[1].max_frequency_hz", "1e+12");
  EXPECT_EQ(s.error_message().find("lines."), std::string::npos) << s.error_message();
}

TEST(RequestValidation, AnAnalysisOptionIsNamedAsTheRequestsOptionNotTheLibrarysField) {
  // ContactForces' sample rate reached the user as "time.sample_rate".
  v1::AnalysisRequest r;
  (*r.mutable_options())["sample-rate"] = "0";
  const auto spec = ws::toAnalysis(r, wheelset::AnalysisKind::kForces);
  const auto s = statusOf([&] { wheelset::runAnalysis(spec.kind, spec.analysis_case, spec.options); });
  expectInvalid(s, "options.sample-rate", "0");
  EXPECT_EQ(s.error_message().find("time."), std::string::npos) << s.error_message();
  (*r.mutable_options())["sample-rate"] = "1000";  // below twice the case's 1000 Hz lines
  const auto low = ws::toAnalysis(r, wheelset::AnalysisKind::kForces);
  expectInvalid(statusOf([&] { wheelset::runAnalysis(low.kind, low.analysis_case, low.options); }),
                "options.sample-rate", "1000");
}

TEST(RequestValidation, AMegabyteValueIsEchoedCutSoTheErrorReachesTheClient) {
  // A 1 MB override key came back as RESOURCE_EXHAUSTED: the message overflowed the client's
  // 8 KiB metadata limit. Now the error itself arrives, naming the field.
  v1::AnalysisCase c;
  (*c.mutable_overrides())[std::string(1 << 20, 'k')] = 1.0;
  const auto s = statusOf([&] { ws::toCase(c); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message().substr(0, 300);
  EXPECT_NE(s.error_message().find("case.overrides.kkk"), std::string::npos) << s.error_message().substr(0, 300);
  EXPECT_LE(s.error_message().size(), ws::kMaxStatusMessageChars);
  // Any error's message is bounded, whatever threw it.
  const auto internal = statusOf([] { throw std::logic_error(std::string(1 << 20, 'z')); });
  EXPECT_EQ(internal.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_LE(internal.error_message().size(), ws::kMaxStatusMessageChars);
}

TEST(StatusCodes, NumericalFailuresDomainErrorsAndBugsHaveTheirOwnCodes) {
  // The model could not solve a valid case: FAILED_PRECONDITION, the message saying so.
  const auto numerical = statusOf([] { wheelset::requireFiniteResult("RMS", NAN, "of the response"); });
  EXPECT_EQ(numerical.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << numerical.error_message();
  EXPECT_EQ(numerical.error_message().rfind(wheelset::kNumericalErrorPrefix, 0), 0u) << numerical.error_message();
  const auto convergence = statusOf([] { throw wheelset::ConvergenceError("an iteration", 1e-12, 1e-3, 50); });
  EXPECT_EQ(convergence.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << convergence.error_message();
  // Outside the model's domain (no stationary regime there): OUT_OF_RANGE, as the proto says.
  const auto domain = statusOf([] { wheelset::requireInDomain(false, "case.speed_m_s", 100, "a regime exists"); });
  EXPECT_EQ(domain.error_code(), grpc::StatusCode::OUT_OF_RANGE) << domain.error_message();
  // A bug: INTERNAL.
  EXPECT_EQ(statusOf([] { throw std::logic_error("an invariant"); }).error_code(), grpc::StatusCode::INTERNAL);
}

class JobManagerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ws::setLogEnabled(false);
    path_ = (std::filesystem::temp_directory_path() /
             ("wheelset_jobs_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db"))
                .string();
    removeFiles();
  }
  void TearDown() override { removeFiles(); }
  void removeFiles() {
    for (const char* suffix : {"", "-wal", "-shm", ".lock"}) std::filesystem::remove(path_ + suffix);
  }
  // A short forced response (2 s after a 1 s transient, coarse lines): about 0.1 s.
  static v1::JobRequest forced() {
    v1::JobRequest r;
    auto* c = r.mutable_forced()->mutable_case_();
    c->set_line_spacing_hz(0.5);
    c->set_duration_s(3);
    c->set_transient_s(1);
    return r;
  }
  std::string path_;
};

TEST_F(JobManagerTest, AFullQueueIsResourceExhaustedAndTheRefusedJobIsNotKept) {
  ws::JobStore store(path_);
  ws::JobManager jobs(store, ws::JobManagerOptions{1, 1, 1, ""});
  // One worker and one waiting place: among three quick submissions at least one is refused
  // (the worker may or may not have taken the first yet).
  int refused = 0, accepted = 0;
  for (int i = 0; i < 3; ++i) {
    const auto s = statusOf([&] { jobs.start(forced(), ""); });
    if (s.ok()) ++accepted;
    else {
      EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
      ++refused;
    }
  }
  EXPECT_GE(refused, 1);
  EXPECT_GE(accepted, 1);
  EXPECT_EQ(store.list(v1::JOB_STATE_UNSPECIFIED, 50, "", false).jobs.size(), static_cast<std::size_t>(accepted));
}

TEST_F(JobManagerTest, ACancelledQueuedJobFreesItsPlaceInTheQueue) {
  ws::JobStore store(path_);
  ws::JobManager jobs(store, ws::JobManagerOptions{1, 1, 1, ""});
  // A linearised study far longer than the test (cancellable between chunks of cases).
  v1::JobRequest long_study;
  auto* study = long_study.mutable_study();
  study->add_outputs("traction_force_rms_n");
  auto* v = study->add_variables();
  v->set_name("guidance_stiffness_n_m");
  v->set_lower(1e7);
  v->set_upper(4e7);
  v->set_levels(20000);
  const v1::Job running = jobs.start(long_study, "");
  for (int polls = 0; polls < 1000 && jobs.get(running.job_id(), false).state() != v1::JOB_STATE_RUNNING; ++polls)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(jobs.get(running.job_id(), false).state(), v1::JOB_STATE_RUNNING);
  const v1::Job queued = jobs.start(forced(), "");  // the one waiting place
  EXPECT_EQ(statusOf([&] { jobs.start(forced(), ""); }).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(jobs.cancel(queued.job_id()).state(), v1::JOB_STATE_CANCELLED);
  const auto again = statusOf([&] { jobs.start(forced(), ""); });
  EXPECT_TRUE(again.ok()) << again.error_message();
  EXPECT_EQ(jobs.cancel(running.job_id()).state(), v1::JOB_STATE_CANCELLED);
}

TEST_F(JobManagerTest, JobsRunCancelAndRerunWithTheRightCodes) {
  ws::JobStore store(path_);
  ws::JobManager jobs(store, ws::JobManagerOptions{1, 4, 1, ""});
  EXPECT_EQ(statusOf([&] { jobs.get("job-none"); }).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(statusOf([&] { jobs.cancel("job-none"); }).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::JobRequest bad = forced();
  bad.mutable_forced()->mutable_case_()->set_time_step_s(1e-3);
  expectInvalid(statusOf([&] { jobs.start(bad, ""); }), "case.time_step_s", "0.001");
  const v1::Job j = jobs.start(forced(), "");
  // Watch it to the end.
  std::int64_t after = 0;
  bool finished = false;
  for (int polls = 0; !finished && polls < 400; ++polls)
    for (const auto& e : jobs.waitEvents(j.job_id(), after, std::chrono::milliseconds(100), &finished)) {
      EXPECT_EQ(e.sequence(), after + 1);
      after = e.sequence();
    }
  ASSERT_TRUE(finished);
  const v1::Job done = jobs.get(j.job_id());
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error_message();
  EXPECT_GT(done.result().forced().values().at("traction_force_rms_time_n"), 0.0);
  EXPECT_EQ(statusOf([&] { jobs.cancel(j.job_id()); }).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  const v1::Job again = jobs.rerun(j.job_id(), "");
  EXPECT_EQ(again.rerun_of(), j.job_id());
  EXPECT_NE(again.job_id(), j.job_id());
}

TEST_F(JobManagerTest, AnIdentificationJobReportsItsFitAndACancelledCalibrationStopsInsideItsFit) {
  ws::JobStore store(path_);
  ws::JobManager jobs(store, ws::JobManagerOptions{1, 4, 1, ""});
  auto wait = [&](const std::string& id, auto&& on_event) {
    std::int64_t after = 0;
    bool finished = false;
    for (int polls = 0; !finished && polls < 1200; ++polls)
      for (const auto& e : jobs.waitEvents(id, after, std::chrono::milliseconds(100), &finished)) {
        after = e.sequence();
        on_event(e);
      }
    return finished;
  };
  v1::JobRequest identify;
  *identify.mutable_analysis() = identifyRequest(kFrequencyFile);
  const v1::Job fit = jobs.start(identify, "");
  int fit_events = 0;
  ASSERT_TRUE(wait(fit.job_id(), [&](const v1::JobEvent& e) { fit_events += e.message() == "least squares"; }));
  const v1::Job fitted = jobs.get(fit.job_id());
  ASSERT_EQ(fitted.state(), v1::JOB_STATE_SUCCEEDED) << fitted.error_message();
  EXPECT_GE(fit_events, 1);  // one per Ceres iteration
  const auto summary = nlohmann::json::parse(fitted.result().analysis().summary_json());
  EXPECT_EQ(summary["status"], "converged");
  ASSERT_EQ(fitted.result().analysis().files_size(), 1);
  EXPECT_NE(fitted.result().analysis().files(0).text().find("track.ballast_stiffness,"), std::string::npos);

  // The calibration takes seconds; cancelled at its first fit event, its fit returns cancelled
  // (the Ceres iteration callback), and the job is CANCELLED with that partial report.
  v1::JobRequest calibrate;
  calibrate.mutable_analysis()->set_analysis("calibrate");
  const v1::Job cal = jobs.start(calibrate, "");
  bool cancelled = false;
  ASSERT_TRUE(wait(cal.job_id(), [&](const v1::JobEvent& e) {
    if (!cancelled && e.message().rfind("stage ", 0) == 0) {
      jobs.cancel(cal.job_id());
      cancelled = true;
    }
  }));
  const v1::Job stopped = jobs.get(cal.job_id());
  EXPECT_EQ(stopped.state(), v1::JOB_STATE_CANCELLED) << stopped.error_message();
  ASSERT_TRUE(stopped.result().has_analysis());
  EXPECT_EQ(nlohmann::json::parse(stopped.result().analysis().summary_json())["status"], "cancelled");
}

// Issue 15's reproduction: at 19.8333 m/s the first torsion mode is overdamped, so its frequency
// does not exist. An Evaluate is FAILED_PRECONDITION saying why; in a BatchEvaluate that case
// records it and the others go on (19 m/s evaluates, 21 m/s is above the motor's synchronous
// speed: outside the model's domain).
TEST_F(JobManagerTest, ANumericalFailureIsFailedPreconditionAndStaysInItsRowOfABatch) {
  ws::JobStore store(path_);
  auto atSpeed = [](double v) {
    wheelset::AnalysisCase c;
    c.operating_point = wheelset::OperatingPointKind::kSpeed;
    c.speed_m_s = v;
    return c;
  };
  const std::vector<wheelset::CaseOutput> torsion = {wheelset::CaseOutput::kTorsionFrequency};
  const auto one = statusOf([&] { ws::evaluateOne(store, atSpeed(19.8333), torsion); });
  EXPECT_EQ(one.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << one.error_message();
  EXPECT_NE(one.error_message().find("torsion_frequency_hz"), std::string::npos) << one.error_message();
  EXPECT_EQ(one.error_message().find("Invalid input"), std::string::npos) << one.error_message();
  const auto rows = ws::evaluateMany(store, {atSpeed(19.0), atSpeed(19.8333), atSpeed(21.0)}, torsion, 1);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].ok) << rows[0].error;
  EXPECT_FALSE(rows[1].ok);
  EXPECT_EQ(rows[1].error.rfind(wheelset::kNumericalErrorPrefix, 0), 0u) << rows[1].error;
  EXPECT_NE(rows[1].error.find("19.8333 m/s"), std::string::npos) << rows[1].error;  // the case's context
  EXPECT_FALSE(rows[2].ok);
  EXPECT_NE(rows[2].error.find("Outside the model's domain. case.speed_m_s = 21"), std::string::npos) << rows[2].error;
}

}  // namespace
