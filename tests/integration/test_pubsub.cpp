// Two real processes on a private domain: one writes 1000 VehicleState samples
// reliably, the other must receive all of them, in order, and report latency.
#include <gtest/gtest.h>

#include "process_util.hpp"

using namespace dynavoid::test;
using namespace std::chrono_literals;

TEST(IntegrationPubSub, ThousandSamplesArriveInOrder) {
  const std::string dir = ::testing::TempDir();
  const std::string probe = DYNAVOID_BIN_DIR "/pubsub_probe";
  Process reader({probe, "reader", "--domain", "41", "--count", "1000", "--timeout", "60"},
                 dir + "/pubsub_reader.log");
  ASSERT_TRUE(reader.started());
  Process writer({probe, "writer", "--domain", "41", "--count", "1000", "--timeout", "60"},
                 dir + "/pubsub_writer.log");
  ASSERT_TRUE(writer.started());
  const int rc_reader = reader.wait(90s);
  const int rc_writer = writer.wait(30s);
  const std::string log = read_file(dir + "/pubsub_reader.log");
  std::printf("%s", log.c_str());
  EXPECT_EQ(rc_reader, 0) << log;
  EXPECT_EQ(rc_writer, 0) << read_file(dir + "/pubsub_writer.log");
  EXPECT_NE(log.find("received 1000 of 1000, out_of_order 0"), std::string::npos);
}
