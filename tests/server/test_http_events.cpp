// The HTTP gateway's wire formats (server/src/http_events.hpp, http_rpc.hpp): Server-Sent Events
// frames (id, event, data lines, blank line; a heartbeat comment), where a reconnect resumes
// (Last-Event-ID over ?after=), and the JSON mapping of the messages (proto field names, enum
// names, int64 as strings, zeros printed, unknown fields refused naming them).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "http_events.hpp"
#include "http_rpc.hpp"
#include "http_status.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;

TEST(HttpEvents, AFrameHasItsIdEventDataAndABlankLine) {
  EXPECT_EQ(ws::sseFrame(7, "job", R"({"sequence":"7"})"), "id: 7\nevent: job\ndata: {\"sequence\":\"7\"}\n\n");
  EXPECT_EQ(ws::sseFrame(std::nullopt, "end", "{}"), "event: end\ndata: {}\n\n");
  // A line break inside the data continues on another data line (the browser joins them with \n).
  EXPECT_EQ(ws::sseFrame(std::nullopt, "error", "a\nb"), "event: error\ndata: a\ndata: b\n\n");
  EXPECT_EQ(ws::sseHeartbeat(), ": keep-alive\n\n");
}

TEST(HttpEvents, AReconnectResumesAfterLastEventIdOverTheQuery) {
  EXPECT_EQ(ws::resumeSequence(std::nullopt, std::nullopt), 0);
  EXPECT_EQ(ws::resumeSequence(std::nullopt, std::string("4")), 4);
  EXPECT_EQ(ws::resumeSequence(std::string("9"), std::string("4")), 9);
  for (const char* bad : {"-1", "x", "3x", "", " 3"}) {
    try {
      (void)ws::resumeSequence(std::string(bad), std::nullopt);
      ADD_FAILURE() << bad;
    } catch (const ws::HttpError& e) {
      EXPECT_EQ(e.http_status, 400);
      EXPECT_EQ(e.field, "Last-Event-ID");
    }
  }
  try {
    (void)ws::resumeSequence(std::nullopt, std::string("later"));
    ADD_FAILURE();
  } catch (const ws::HttpError& e) {
    EXPECT_EQ(e.field, "after");
  }
}

TEST(HttpJson, MessagesPrintWithProtoNamesEnumNamesInt64StringsAndZeros) {
  v1::JobEvent e;
  e.set_job_id("job-1");
  e.set_sequence(3);
  e.set_state(v1::JOB_STATE_RUNNING);
  const std::string text = ws::messageJson(e);
  EXPECT_EQ(text.find('\n'), std::string::npos);  // one line: an SSE data line holds it
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["job_id"], "job-1");
  EXPECT_EQ(j["sequence"], "3");
  EXPECT_EQ(j["state"], "JOB_STATE_RUNNING");
  EXPECT_EQ(j["evaluations_done"], "0");
  EXPECT_EQ(j["iteration"], 0);
}

TEST(HttpJson, AnUnknownFieldOrMalformedJsonIsRefusedNamingIt) {
  v1::JobRequest r;
  try {
    ws::parseJsonMessage(R"({"optimisation":{"max_iterations":3,"bogus":1}})", &r);
    ADD_FAILURE();
  } catch (const ws::HttpError& e) {
    EXPECT_EQ(e.http_status, 400);
    EXPECT_EQ(e.field, "optimisation.bogus");
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
  }
  EXPECT_THROW(ws::parseJsonMessage(R"({"optimisation":)", &r), ws::HttpError);
  ws::parseJsonMessage(R"({"optimisation":{"max_iterations":3,"time_recheck":false}})", &r);
  EXPECT_EQ(r.optimisation().max_iterations(), 3);
  v1::ListJobsRequest empty;
  ws::parseJsonMessage("  ", &empty);  // no body: the default request
  EXPECT_EQ(empty.page_size(), 0);
}

TEST(HttpRpc, TheComputeMethodsAreTheEvaluationsAndTheAnalyses) {
  for (const char* m : {"Evaluate", "BatchEvaluate", "Modes", "Campbell"}) {
    ASSERT_NE(ws::serviceMethod(m), nullptr) << m;
    EXPECT_TRUE(ws::isComputeMethod(*ws::serviceMethod(m))) << m;
  }
  for (const char* m : {"GetJob", "ListJobs", "StartStudy", "CancelJob", "GetModelInfo"})
    EXPECT_FALSE(ws::isComputeMethod(*ws::serviceMethod(m))) << m;
  EXPECT_EQ(ws::serviceMethod("Nope"), nullptr);
}
