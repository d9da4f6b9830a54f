// wheelset-job-worker: one study, forced response or analysis (Hopf and the Ceres fits
// included) per process, for wheelset-server (worker_session.hpp). Links Ceres, never Ipopt.
#include "worker_session.hpp"

#include <iostream>
#include <stdexcept>
#include <string>

#include "library_versions.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/optimiser/library_versions.hpp"

int main(int argc, char** argv) {
  using namespace wheelset::server;
  namespace v1 = wheelset::v1;
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << wheelset::versionText("wheelset-job-worker",
                                       {wheelset::proto::protobufLibrary(), wheelset::optimiser::ceresLibrary()});
    return 0;
  }
  return workerMain(argc, argv, "wheelset-job-worker", [](const v1::JobRequest& r, const JobContext& ctx) {
    switch (r.kind_case()) {
      case v1::JobRequest::kStudy: return runStudy(r.study(), ctx);
      case v1::JobRequest::kForced: return runForced(r.forced(), ctx);
      case v1::JobRequest::kAnalysis: return runAnalysisJob(r.analysis(), ctx);
      default: throw std::runtime_error("wheelset-job-worker was given a job of another kind");
    }
  });
}
