// wheelset-optimise-worker: one design optimisation per process, for wheelset-server
// (worker_session.hpp), so that Ipopt's one solve per process holds per job and two run at once.
// Links Ipopt, never Ceres.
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
    std::cout << wheelset::versionText("wheelset-optimise-worker",
                                       {wheelset::proto::protobufLibrary(), wheelset::optimiser::ipoptLibrary()});
    return 0;
  }
  return workerMain(argc, argv, "wheelset-optimise-worker", [](const v1::JobRequest& r, const JobContext& ctx) {
    if (r.kind_case() != v1::JobRequest::kOptimisation)
      throw std::runtime_error("wheelset-optimise-worker was given a job of another kind");
    return runOptimisation(r.optimisation(), ctx);
  });
}
