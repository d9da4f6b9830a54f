#include "job_start.hpp"

#include <cstdio>
#include <iostream>

#include "job_json.hpp"
#include "remote_client.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

int startJob(const std::map<std::string, CommandFunction>& kinds, const std::vector<std::string>& argv) {
  std::string list;
  for (const auto& [k, f] : kinds) list += (list.empty() ? "" : ", ") + k;
  if (argv.size() < 2) throw ValidationError("job start", "(missing)", "job start takes a kind: " + list);
  const auto it = kinds.find(argv[1]);
  if (it == kinds.end())
    throw ValidationError("job start", "'" + argv[1] + "'",
                          "a kind the server runs as a job: " + list);
  std::vector<std::string> rest(argv.begin() + 2, argv.end());
  bool json = false;
  for (const auto& x : rest) json = json || x == "--json";
  setDetachJobs(true);
  try {
    it->second(rest);
  } catch (const JobDetached& d) {
    if (json) std::cout << jobJson(d.job).dump(2) << '\n';
    else std::printf("%s\n", d.job.job_id().c_str());
    return 0;
  }
  throw RemoteError(1, "the command finished without starting a job");
}

}  // namespace wheelset::cli
