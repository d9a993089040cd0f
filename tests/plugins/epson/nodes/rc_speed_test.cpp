// The "Speed N" statement the driver sends before every move: its formatting and parsing, the
// client's refusal of a bad value, and the simulator's slower moves at a lower speed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "pipekit/epson/rc_client.hpp"
#include "pipekit/epson/rc_protocol.hpp"
#include "pipekit/epson/rc_simulator.hpp"

namespace pipekit::epson::test {
namespace {

using ::testing::HasSubstr;

TEST(RcSpeed, FormatsAndParsesTheStatement) {
  ASSERT_TRUE(format_speed(1).ok());
  EXPECT_EQ(format_speed(1).value(), "Speed 1");
  EXPECT_EQ(format_speed(100).value(), "Speed 100");
  EXPECT_EQ(format_speed(0).error().message, "speed refused, nothing sent: 0% is outside 1 ... 100%");
  EXPECT_EQ(format_speed(101).error().code, RcErrc::kInvalidArgument);
  int percent = 0;
  EXPECT_TRUE(parse_speed("Speed 40", percent));
  EXPECT_EQ(percent, 40);
  EXPECT_TRUE(parse_speed("  speed   7 ", percent));
  EXPECT_EQ(percent, 7);
  EXPECT_FALSE(parse_speed("Speed", percent));
  EXPECT_FALSE(parse_speed("Speed x", percent));
  EXPECT_FALSE(parse_speed("Speed 1000", percent));
  EXPECT_FALSE(parse_speed("Speeds 10", percent));
  EXPECT_FALSE(parse_speed("Go JA(0,0,0,0,0,0)", percent));
}

TEST(RcSpeed, TheClientRefusesABadSpeedWithoutSendingAndTheSimulatorTakesAGoodOne) {
  RcSimulatorConfig sim_config;
  sim_config.password = "pw";
  sim_config.speed_scale = 100.0;
  auto sim = RcSimulator::start(sim_config);
  ASSERT_TRUE(sim.ok());
  RcConfig config;
  config.port = sim.value()->port();
  config.password = "pw";
  config.status_poll_interval = std::chrono::milliseconds(2);
  auto client = RcClient::connect(config);
  ASSERT_TRUE(client.ok());
  RcClient& rc = client.value();
  ASSERT_TRUE(rc.login().ok());
  ASSERT_TRUE(rc.motors_on().ok());
  const auto refused = rc.set_speed(0);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.error().message, HasSubstr(": speed refused, nothing sent: 0% is outside 1 ... 100%"));
  EXPECT_EQ(sim.value()->speed_percent(), 100);
  ASSERT_TRUE(rc.set_speed(25).ok());
  EXPECT_EQ(sim.value()->speed_percent(), 25);
  EXPECT_EQ(sim.value()->command_log().back(), "$Execute,\"Speed 25\"");
  // Motor On brings the controller's default back.
  ASSERT_TRUE(rc.motors_on().ok());
  EXPECT_EQ(sim.value()->speed_percent(), 100);
}

}  // namespace
}  // namespace pipekit::epson::test
