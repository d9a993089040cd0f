// openni2_camera where the library is present and no camera is (CI): configure fails at once with a
// clear message, and the parameters are still checked.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "rgbd_test_util.hpp"

// OpenNI2 unloads its driver modules at shutdown without freeing what they allocated, and
// LeakSanitizer then reports leaks in code that is no longer mapped (not ours). Leak checking is off for
// this test binary only; the address and undefined-behaviour checks stay on. Unused without a sanitizer.
extern "C" __attribute__((visibility("default"), used)) const char* __asan_default_options() { return "detect_leaks=0"; }

namespace pipekit::rgbd::test {
namespace {

using ::testing::HasSubstr;

#ifdef PIPEKIT_RGBD_HAVE_OPENNI2

TEST(Openni2Camera, WithoutADeviceConfigureFailsWithAClearError) {
  // Bounded by construction: the device list is read once, nothing waits for a device to appear.
  const std::string e = configure_error("openni2_camera", "{}");
  EXPECT_THAT(e, HasSubstr("node 'node' (openni2_camera)"));
  EXPECT_THAT(e, HasSubstr("no OpenNI2 device found: is the camera plugged in and powered, and may this user open it "
                           "(the udev rules of libopenni2-0)?"));
}

TEST(Openni2Camera, RefusesBadParametersBeforeLookingForADevice) {
  const std::string e = configure_error("openni2_camera", "{fps: 0, color_width: -1}");
  EXPECT_THAT(e, HasSubstr("fps"));
  EXPECT_THAT(e, HasSubstr("color_width"));
}

#else

TEST(Openni2Camera, NotBuiltWithoutTheLibrary) {
  EXPECT_THAT(configure_error("openni2_camera", "{}"), HasSubstr("unknown node type 'openni2_camera'"));
}

#endif

}  // namespace
}  // namespace pipekit::rgbd::test
