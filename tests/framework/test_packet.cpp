#include <gmock/gmock.h>

#include "pipekit/packet.hpp"
#include "pipekit/status.hpp"
#include "pipekit/types/image.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_util.hpp"

namespace pipekit {
namespace {

TEST(Status, ComparesCodeAndMessageAndPrintsTheMessage) {
  EXPECT_EQ(Status::ok(), Status());
  EXPECT_EQ(Status::error("a"), Status::error("a"));
  EXPECT_NE(Status::error("a"), Status::error("b"));
  EXPECT_NE(Status::ok(), Status::end_of_stream());
  std::ostringstream s;
  s << Status::ok() << "; " << Status::end_of_stream() << "; " << Status::error("frame 3: no depth");
  EXPECT_EQ(s.str(), "ok; end of stream; error: frame 3: no depth");
}

TEST(Packet, CopiesShareOnePayload) {
  Packet a = Packet::make<Image>(Timestamp(5), 3, Image::allocate(64, 32, PixelFormat::kBgr8));
  Packet b = a;
  EXPECT_EQ(a.payload_address(), b.payload_address());
  EXPECT_EQ(a.use_count(), 2u);
  EXPECT_EQ(b.timestamp(), Timestamp(5));
  EXPECT_EQ(b.sequence(), 3u);
  EXPECT_EQ(b.type_name(), "pipekit/Image");
  EXPECT_EQ(b.get<Image>().width, 64);
}

TEST(Packet, ReadingAsTheWrongTypeThrowsNamingBoth) {
  Packet p = Packet::make<std::int64_t>(Timestamp(0), 0, 42);
  EXPECT_EQ(p.try_get<double>(), nullptr);
  try {
    (void)p.get<Image>();
    FAIL();
  } catch (const TypeError& e) {
    EXPECT_STREQ(e.what(), "packet holds pipekit/Int64, read as pipekit/Image");
  }
}

TEST(Packet, EmptyPacketIsSafe) {
  Packet p;
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(p.try_get<std::int64_t>(), nullptr);
  EXPECT_THROW((void)p.get<std::int64_t>(), TypeError);
}

TEST(Types, RefusesOneNameWithTwoLayouts) {
  intern_type("test/Layout", 8, 8);
  EXPECT_THROW(intern_type("test/Layout", 16, 8), TypeError);
  EXPECT_EQ(find_type("test/Layout")->size, 8u);
}

}  // namespace
}  // namespace pipekit

#include "pipekit/data.hpp"

namespace pipekit::engine::test {
namespace {

TEST(DataFiles, FindsTheShippedConfigsFromTheBuildTree) {
  const std::filesystem::path robot = find_data_file("configs/robots/epson_c4_a901s.yaml");
  ASSERT_FALSE(robot.empty()) << data_dirs_text();
  EXPECT_TRUE(std::filesystem::exists(robot));
  EXPECT_TRUE(find_data_file("configs/robots/no_such_robot.yaml").empty());
}

TEST(DataFiles, SearchesPipekitDataPathFirst) {
  TempDir dir;
  std::filesystem::create_directories(dir.path / "configs" / "robots");
  std::ofstream(dir.path / "configs" / "robots" / "epson_c4_a901s.yaml") << "name: mine\n";
  ::setenv("PIPEKIT_DATA_PATH", ("/no/such/dir:" + dir.path.string()).c_str(), 1);
  const std::filesystem::path robot = find_data_file("configs/robots/epson_c4_a901s.yaml");
  ::unsetenv("PIPEKIT_DATA_PATH");
  EXPECT_EQ(robot, dir.path / "configs" / "robots" / "epson_c4_a901s.yaml");
}

}  // namespace
}  // namespace pipekit::engine::test
