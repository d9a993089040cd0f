// What the device nodes share, tested without a device: the device clock and the pinhole model.

#include "camera_common.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace pipekit::rgbd::test {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

TEST(DeviceClock, KeepsTheDevicesSpacingFromTheFirstArrival) {
  DeviceClock clock;
  // Device ticks in microseconds; frames arrive 5 ms after capture, with jitter the stamps ignore.
  EXPECT_EQ(clock.stamp(1'000'000, microseconds(1), Timestamp(50'000'000)).ns, 50'000'000);
  EXPECT_EQ(clock.stamp(1'033'333, microseconds(1), Timestamp(84'100'000)).ns, 83'333'000);
  EXPECT_EQ(clock.stamp(1'066'667, microseconds(1), Timestamp(116'900'000)).ns, 116'667'000);
  EXPECT_EQ(clock.resets(), 0U);
}

TEST(DeviceClock, StartsOverWhenTheClocksDriftApartOrTheDeviceStepsBack) {
  DeviceClock clock(milliseconds(500));
  EXPECT_EQ(clock.stamp(0, microseconds(1), Timestamp(1'000'000'000)).ns, 1'000'000'000);
  // The device clock says 0.1 s later, the host 2 s later: too far apart, re-anchored on arrival.
  EXPECT_EQ(clock.stamp(100'000, microseconds(1), Timestamp(3'000'000'000)).ns, 3'000'000'000);
  EXPECT_EQ(clock.resets(), 1U);
  // A device that restarted its clock: stamps stay in order.
  const Timestamp t = clock.stamp(10, microseconds(1), Timestamp(3'000'000'000));
  EXPECT_GT(t.ns, 3'000'000'000);
  EXPECT_EQ(clock.resets(), 2U);
}

TEST(PinholeFromFov, PutsTheFocalLengthWhereTheFieldOfViewEnds) {
  const CameraInfo c = pinhole_from_fov("color", 640, 480, M_PI / 2, 2 * std::atan(0.75));
  EXPECT_EQ(c.frame_id, "color");
  EXPECT_NEAR(c.fx, 320.0, 1e-9);
  EXPECT_NEAR(c.fy, 320.0, 1e-9);
  EXPECT_EQ(c.cx, 319.5);
  EXPECT_EQ(c.cy, 239.5);
  EXPECT_EQ(c.distortion[0], 0.0);
}

}  // namespace
}  // namespace pipekit::rgbd::test
