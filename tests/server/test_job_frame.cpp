// The job workers' frames (server/src/job_frame.hpp): round trips through the decoder and through
// a pipe, a stream cut anywhere inside a frame refused, malformed headers refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "job_frame.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;

namespace {

v1::JobEvent someEvent() {
  v1::JobEvent e;
  e.set_iteration(7);
  e.set_objective(0.1 + 0.2);  // not exactly representable: compared bit for bit
  (*e.mutable_best_point())["crown_position_m"] = 1.0 / 3.0;
  e.set_message("least squares");
  return e;
}

}  // namespace

TEST(JobFrame, AFrameIsItsKindItsLittleEndianLengthAndItsPayload) {
  const std::string f = ws::encodeFrame(ws::FrameKind::kEvent, std::string(258, 'x'));
  ASSERT_EQ(f.size(), ws::kFrameHeaderBytes + 258);
  EXPECT_EQ(f[0], 'E');
  EXPECT_EQ(static_cast<unsigned char>(f[1]), 2u);  // 258 = 0x0102, low byte first
  EXPECT_EQ(static_cast<unsigned char>(f[2]), 1u);
  EXPECT_EQ(f[3], 0);
  EXPECT_EQ(f[4], 0);
}

TEST(JobFrame, FramesRoundTripThroughTheDecoderInAnyPieces) {
  const std::string event = someEvent().SerializeAsString();
  const std::string stream = ws::encodeFrame(ws::FrameKind::kEvent, event) +
                             ws::encodeFrame(ws::FrameKind::kResult, "") +
                             ws::encodeFrame(ws::FrameKind::kFailure, ws::encodeFailure(ws::FailureClass::kOutOfMemory, "out of memory"));
  for (std::size_t piece : {std::size_t{1}, std::size_t{3}, stream.size()}) {
    ws::FrameDecoder d;
    std::vector<ws::Frame> frames;
    for (std::size_t at = 0; at < stream.size(); at += piece) {
      d.append(std::string_view(stream).substr(at, piece));
      while (auto f = d.next()) frames.push_back(*f);
    }
    EXPECT_NO_THROW(d.finish());
    ASSERT_EQ(frames.size(), 3u) << "pieces of " << piece;
    EXPECT_EQ(frames[0].kind, ws::FrameKind::kEvent);
    v1::JobEvent back;
    ASSERT_TRUE(back.ParseFromString(frames[0].payload));
    EXPECT_EQ(back.SerializeAsString(), event);
    EXPECT_EQ(back.objective(), 0.1 + 0.2);
    EXPECT_EQ(frames[1].kind, ws::FrameKind::kResult);
    EXPECT_TRUE(frames[1].payload.empty());
    const ws::Failure failure = ws::decodeFailure(frames[2].payload);
    EXPECT_EQ(failure.cls, ws::FailureClass::kOutOfMemory);
    EXPECT_EQ(failure.message, "out of memory");
  }
}

TEST(JobFrame, AStreamCutAnywhereInsideAFrameIsRefused) {
  const std::string frame = ws::encodeFrame(ws::FrameKind::kEvent, someEvent().SerializeAsString());
  for (std::size_t cut = 1; cut < frame.size(); ++cut) {
    ws::FrameDecoder d;
    d.append(std::string_view(frame).substr(0, cut));
    EXPECT_FALSE(d.next().has_value()) << "cut at " << cut;
    EXPECT_THROW(d.finish(), ws::FrameError) << "cut at " << cut;
  }
}

TEST(JobFrame, AnUnknownKindAnOverlongFrameAndAFailureWithoutItsClassAreRefused) {
  ws::FrameDecoder unknown;
  unknown.append(std::string("Z\0\0\0\0", 5));
  EXPECT_THROW(unknown.next(), ws::FrameError);
  ws::FrameDecoder overlong;
  overlong.append(std::string("E\xff\xff\xff\xff", 5));  // 4 GiB - 1 > kMaxFramePayload
  EXPECT_THROW(overlong.next(), ws::FrameError);
  EXPECT_THROW(ws::decodeFailure(""), ws::FrameError);
  EXPECT_THROW(ws::decodeFailure("?message"), ws::FrameError);
}

TEST(JobFrame, FramesRoundTripThroughAPipeAndItsEndIsSeenBetweenFrames) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::string big(200000, 'y');  // beyond a pipe's 64 KiB buffer: written while read
  std::thread writer([&] {
    EXPECT_TRUE(ws::writeFrame(fds[1], ws::FrameKind::kRequest, big));
    EXPECT_TRUE(ws::writeFrame(fds[1], ws::FrameKind::kCacheEntry, "entry"));
    close(fds[1]);
  });
  auto first = ws::readFrame(fds[0]);
  auto second = ws::readFrame(fds[0]);
  auto end = ws::readFrame(fds[0]);
  writer.join();
  close(fds[0]);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->kind, ws::FrameKind::kRequest);
  EXPECT_EQ(first->payload, big);
  EXPECT_EQ(second->payload, "entry");
  EXPECT_FALSE(end.has_value());
}

TEST(JobFrame, APipeThatEndsInsideAFrameIsRefused) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::string frame = ws::encodeFrame(ws::FrameKind::kEvent, "0123456789");
  ASSERT_EQ(write(fds[1], frame.data(), frame.size() - 3), static_cast<ssize_t>(frame.size() - 3));
  close(fds[1]);
  EXPECT_THROW(ws::readFrame(fds[0]), ws::FrameError);
  close(fds[0]);
}
