#include "dds_publisher.hpp"

#include <chrono>
#include <cmath>
#include <thread>

namespace pipekit::dds {

NodeSpec DdsPublisher::spec() {
  return NodeSpec::make<Params>("Publishes packets on a DDS topic as ROS 2 messages (Cyclone DDS)")
      .describe("The message parameter picks the type on the wire and the input that carries it; see docs/dds.md.")
      .input(kImage)
      .input(kCameraInfo)
      .input(kRgbdCameraInfo)
      .input(kDetections)
      .input(kLocalisedObjects)
      .input(kPose)
      .input(kRobotState)
      .input(kMotionResult)
      .input(kGripperState)
      .wake_on_any();
}

DdsPublisher::~DdsPublisher() { stop(); }

void DdsPublisher::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  endpoint_.open(cfg, params_.endpoint, true);
  conv_.frame_id = params_.frame_id;
  conv_.joint_names = params_.joint_names;
  auto qos = make_qos(endpoint_.qos);
  writer_ = dds_create_writer(endpoint_.participant->handle(), endpoint_.topic, qos.get(), nullptr);
  if (writer_ < 0) {
    const dds_return_t rc = writer_;
    writer_ = 0;
    cfg.fail("topic", "cannot create a DDS writer on " + endpoint_.describe() + ": " + dds_error_text(rc));
  }
}

Status DdsPublisher::start(Context& ctx) {
  if (endpoint_.system_clock) conv_.stamp_offset_ns = system_clock_offset_ns(ctx);
  if (params_.wait_for_subscribers > 0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(params_.wait_timeout_s);
    dds_publication_matched_status_t st{};
    for (;;) {
      if (dds_get_publication_matched_status(writer_, &st) < 0) st.current_count = 0;
      if (st.current_count >= static_cast<std::uint32_t>(params_.wait_for_subscribers)) break;
      if (ctx.stop_requested()) return Status::ok();
      if (std::chrono::steady_clock::now() >= deadline)
        return Status::error("no " + std::to_string(params_.wait_for_subscribers) + " subscriber(s) on " +
                             endpoint_.describe() + " within " + std::to_string(params_.wait_timeout_s) + " s (" +
                             std::to_string(st.current_count) + " matched): is the other side running, on the same "
                             "domain, interface and QoS?");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return Status::ok();
}

const Packet* DdsPublisher::incoming(Context& ctx, const char*& port) const {
#define PIPEKIT_DDS_PORT(k)       \
  if (ctx.has(k)) {               \
    port = k.name;                \
    return &ctx.packet(k);        \
  }
  PIPEKIT_DDS_PORT(kImage)
  PIPEKIT_DDS_PORT(kCameraInfo)
  PIPEKIT_DDS_PORT(kRgbdCameraInfo)
  PIPEKIT_DDS_PORT(kDetections)
  PIPEKIT_DDS_PORT(kLocalisedObjects)
  PIPEKIT_DDS_PORT(kPose)
  PIPEKIT_DDS_PORT(kRobotState)
  PIPEKIT_DDS_PORT(kMotionResult)
  PIPEKIT_DDS_PORT(kGripperState)
#undef PIPEKIT_DDS_PORT
  port = nullptr;
  return nullptr;
}

Status DdsPublisher::process(Context& ctx) {
  const char* port = nullptr;
  const Packet* p = incoming(ctx, port);
  if (p == nullptr) return Status::ok();
  const MessageInfo& m = *endpoint_.message;
  if (std::string_view(port) != m.port)
    return Status::error(std::string("a packet arrived on input '") + port + "' but message " + m.ros_type +
                         " is published from input '" + m.port + "'");
  dds_return_t rc = DDS_RETCODE_OK;
  try {
    with_sample(m.kind, *p, conv_, [&](const void* sample) { rc = dds_write(writer_, sample); });
  } catch (const std::exception& e) {
    return Status::error(std::string(m.ros_type) + " on " + endpoint_.dds_topic + ": " + e.what());
  }
  if (rc == DDS_RETCODE_TIMEOUT)
    return Status::error("writing to " + endpoint_.describe() + " timed out after max_blocking_s = " +
                         std::to_string(params_.endpoint.max_blocking_s) +
                         " s: a reliable subscriber does not keep up (raise max_blocking_s, or use best_effort)");
  if (rc < 0) return Status::error("writing to " + endpoint_.describe() + " failed: " + dds_error_text(rc));
  ++written_;
  stamps_.add(p->timestamp().ns);
  return Status::ok();
}

Status DdsPublisher::linger(Context& ctx) {
  (void)ctx;
  if (writer_ <= 0 || endpoint_.qos.reliability != "reliable" || params_.linger_s <= 0) return Status::ok();
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_, &st) < 0 || st.current_count == 0) return Status::ok();
  const dds_return_t rc = dds_wait_for_acks(writer_, static_cast<dds_duration_t>(std::llround(params_.linger_s * 1e9)));
  if (rc == DDS_RETCODE_TIMEOUT)
    ctx.log(LogLevel::kWarning, "not every subscriber of " + endpoint_.dds_topic + " acknowledged the last samples within " +
                                    std::to_string(params_.linger_s) + " s (linger_s)");
  return Status::ok();
}

Status DdsPublisher::end_of_stream(Context& ctx) {
  ctx.log(LogLevel::kInfo, "wrote " + std::to_string(written_) + " samples to " + endpoint_.describe() + "; " + stamps_.str());
  return linger(ctx);
}

void DdsPublisher::stop() {
  if (writer_ > 0) dds_delete(writer_);
  writer_ = 0;
  endpoint_.close();
}

}  // namespace pipekit::dds
