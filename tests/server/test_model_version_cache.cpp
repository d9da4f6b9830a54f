// The server's evaluation cache (store_evaluation_cache.cpp) answers only for the model that is
// running: an entry stored under another model version (the same case and outputs, e.g. from a
// build before a model source changed, whose hash, part of modelVersion(), differs) is not
// returned, and one stored under this build's model version is.
#include <gtest/gtest.h>

#include <string>

#include "evaluation.hpp"
#include "job_store.hpp"
#include "temp_store.hpp"
#include "wheelset/case/version.hpp"

namespace ws = wheelset::server;

namespace {

const std::string kCase = R"({"seed":1})";
const std::string kOutputs = "traction_force_rms_n";

TEST(ModelVersionCache, AnEntryOfAnotherModelVersionIsNotReturned) {
  wheelset::test::TempStorePath temp{"wheelset_model_cache"};
  ws::JobStore store(temp.path());
  // The same project version with another model hash, and the version before hashes existed.
  for (const std::string& other : {"wheelset-solver " + wheelset::projectVersion() + "+000000000000",
                                   std::string("wheelset-solver 0.1.0")}) {
    ASSERT_NE(other, wheelset::modelVersion());
    store.storeValues(other, kCase, kOutputs, {{kOutputs, 1.0}});
  }
  ws::StoreEvaluationCache cache(store);
  EXPECT_FALSE(cache.lookup(kCase, kOutputs).has_value());

  cache.store(kCase, kOutputs, {{kOutputs, 2.0}});
  const auto hit = cache.lookup(kCase, kOutputs);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->at(kOutputs), 2.0);
  // Stored under this build's model version, not one of the others.
  EXPECT_EQ(store.cachedValues(wheelset::modelVersion(), kCase, kOutputs)->at(kOutputs), 2.0);
  EXPECT_EQ(store.cachedValues("wheelset-solver 0.1.0", kCase, kOutputs)->at(kOutputs), 1.0);
}

}  // namespace
