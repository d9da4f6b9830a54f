// A job's result over the wire in chunks (server/src/result_chunks.hpp, result_reader.hpp,
// proto/convert/result_assembly.hpp): read from the store piece by piece, streamed in chunks no
// larger than asked, reassembled into the very bytes stored; every malformed sequence of chunks
// refused; the chunk size bounded; the errors of a job without a result.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "job_store.hpp"
#include "result_assembly.hpp"
#include "result_chunks.hpp"
#include "result_reader.hpp"
#include "store_fixtures.hpp"
#include "temp_store.hpp"
#include "wheelset/numerics/validation.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;
using wheelset::test::codeOf;
using wheelset::test::finishWithResult;

namespace {

class ResultChunksTest : public ::testing::Test {
 protected:
  wheelset::test::TempStorePath temp_{"wheelset_chunks"};
  const std::string& path_ = temp_.path();
};

std::vector<v1::JobResultChunk> streamAll(ws::ResultReader& reader, int chunk) {
  std::vector<v1::JobResultChunk> out;
  EXPECT_TRUE(ws::streamChunks(
      reader.size(), chunk, [&](std::int64_t offset, int n) { return reader.read(offset, n); },
      [&](const v1::JobResultChunk& c) {
        out.push_back(c);
        return true;
      }));
  return out;
}

v1::JobResultChunk chunkOf(std::int64_t offset, std::int64_t total, const std::string& data, bool last) {
  v1::JobResultChunk c;
  c.set_offset(offset);
  c.set_total_bytes(total);
  c.set_data(data);
  c.set_last(last);
  return c;
}

TEST_F(ResultChunksTest, AResultLargerThanAChunkComesBackInOrderedChunksAsTheBytesStored) {
  ws::JobStore store(path_);
  // Over 16 chunks of the smallest size and not a multiple of it: a short last chunk.
  const v1::JobResult original = wheelset::test::resultOfSize(16 * ws::kMinChunkBytes + 12345);
  const std::size_t bytes = original.ByteSizeLong();
  finishWithResult(store, "job-big", original);
  const auto reader = store.openResult("job-big");
  ASSERT_EQ(reader->size(), static_cast<std::int64_t>(bytes));
  const auto chunks = streamAll(*reader, ws::kMinChunkBytes);
  ASSERT_EQ(chunks.size(), 17u);
  wheelset::proto::ResultAssembler assembler;
  std::int64_t offset = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(chunks[i].offset(), offset);
    EXPECT_EQ(chunks[i].total_bytes(), static_cast<std::int64_t>(bytes));
    EXPECT_LE(chunks[i].data().size(), static_cast<std::size_t>(ws::kMinChunkBytes));
    EXPECT_EQ(chunks[i].last(), i + 1 == chunks.size());
    offset += static_cast<std::int64_t>(chunks[i].data().size());
    EXPECT_FALSE(assembler.complete());
    assembler.add(chunks[i]);
  }
  ASSERT_TRUE(assembler.complete());
  EXPECT_EQ(assembler.result().SerializeAsString(), original.SerializeAsString());
  // The default chunk: one chunk for this result.
  const auto reader2 = store.openResult("job-big");
  EXPECT_EQ(streamAll(*reader2, ws::chunkBytes(0)).size(), 2u);  // 1 MiB + the rest
}

TEST_F(ResultChunksTest, AStreamStartedBeforeADeleteReadsTheWholeResult) {
  ws::JobStore store(path_);
  const v1::JobResult original = wheelset::test::resultOfSize(4 * ws::kMinChunkBytes);
  finishWithResult(store, "job-a", original);
  const auto reader = store.openResult("job-a");  // its own snapshot of the store
  const std::string first = reader->read(0, ws::kMinChunkBytes);
  store.remove("job-a");
  std::string all = first + reader->read(ws::kMinChunkBytes, static_cast<int>(reader->size()) - ws::kMinChunkBytes);
  EXPECT_EQ(all, original.SerializeAsString());
  EXPECT_EQ(codeOf([&] { store.openResult("job-a"); }), grpc::StatusCode::NOT_FOUND);
}

TEST_F(ResultChunksTest, AnEmptyResultIsOneEmptyLastChunk) {
  ws::JobStore store(path_);
  finishWithResult(store, "job-empty", v1::JobResult{});
  const auto reader = store.openResult("job-empty");
  const auto chunks = streamAll(*reader, ws::kDefaultChunkBytes);
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_TRUE(chunks[0].last());
  EXPECT_EQ(chunks[0].total_bytes(), 0);
  wheelset::proto::ResultAssembler assembler;
  assembler.add(chunks[0]);
  EXPECT_TRUE(assembler.complete());
  EXPECT_EQ(assembler.result().kind_case(), v1::JobResult::KIND_NOT_SET);
}

TEST_F(ResultChunksTest, AJobWithoutAResultIsRefusedNamingItsState) {
  ws::JobStore store(path_);
  store.insert(wheelset::test::queuedJob("job-q"));
  EXPECT_EQ(codeOf([&] { store.openResult("job-none"); }), grpc::StatusCode::NOT_FOUND);
  try {
    store.openResult("job-q");
    ADD_FAILURE() << "a queued job has no result";
  } catch (const ws::RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(std::string(e.what()).find("JOB_STATE_QUEUED"), std::string::npos) << e.what();
  }
}

TEST(ResultAssembly, EveryChunkMustContinueTheLastOne) {
  const auto refused = [](std::vector<v1::JobResultChunk> chunks) {
    wheelset::proto::ResultAssembler a;
    try {
      for (const auto& c : chunks) a.add(c);
    } catch (const std::runtime_error&) {
      return true;
    }
    return false;
  };
  EXPECT_FALSE(refused({chunkOf(0, 6, "abc", false), chunkOf(3, 6, "def", true)}));
  EXPECT_TRUE(refused({chunkOf(0, 6, "abc", false), chunkOf(4, 6, "ef", true)}));        // a gap
  EXPECT_TRUE(refused({chunkOf(0, 6, "abc", false), chunkOf(2, 6, "cdef", true)}));      // an overlap
  EXPECT_TRUE(refused({chunkOf(0, 6, "abc", false), chunkOf(3, 7, "def", true)}));       // the total changed
  EXPECT_TRUE(refused({chunkOf(0, 6, "abc", false), chunkOf(3, 6, "defg", true)}));      // beyond the total
  EXPECT_TRUE(refused({chunkOf(0, 6, "abc", true)}));                                     // last, but short
  EXPECT_TRUE(refused({chunkOf(0, 3, "abc", true), chunkOf(3, 3, "", true)}));           // after the last
  wheelset::proto::ResultAssembler incomplete;
  incomplete.add(chunkOf(0, 6, "abc", false));
  EXPECT_THROW(incomplete.result(), std::runtime_error);
}

TEST(ResultChunks, TheChunkSizeIsTheDefaultOrWithinItsBounds) {
  EXPECT_EQ(ws::chunkBytes(0), ws::kDefaultChunkBytes);
  EXPECT_EQ(ws::chunkBytes(ws::kMinChunkBytes), ws::kMinChunkBytes);
  EXPECT_EQ(ws::chunkBytes(ws::kMaxChunkBytes), ws::kMaxChunkBytes);
  EXPECT_LT(ws::kMaxChunkBytes, ws::kDefaultClientReceiveBytes);  // a chunk and its framing reach any client
  for (std::int64_t bad : {std::int64_t{1}, std::int64_t{ws::kMinChunkBytes - 1}, std::int64_t{ws::kMaxChunkBytes + 1},
                           std::int64_t{-5}}) {
    try {
      ws::chunkBytes(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const wheelset::ValidationError& e) {
      EXPECT_EQ(e.field(), "max_chunk_bytes");
      EXPECT_EQ(e.value(), std::to_string(bad));
    }
  }
}

}  // namespace
