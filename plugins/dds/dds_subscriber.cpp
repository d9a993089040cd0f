#include "dds_subscriber.hpp"

#include "ros2_msgs.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>

namespace pipekit::dds {

std::uint8_t* BufferPool::get(std::size_t bytes, std::size_t& capacity) {
  {
    std::lock_guard lock(mutex_);
    for (auto it = free_.begin(); it != free_.end(); ++it) {
      if (it->second >= bytes) {
        std::uint8_t* b = it->first;
        capacity = it->second;
        free_.erase(it);
        return b;
      }
    }
  }
  capacity = bytes;
  return static_cast<std::uint8_t*>(std::malloc(bytes));
}

void BufferPool::put(std::uint8_t* buffer, std::size_t capacity) {
  std::lock_guard lock(mutex_);
  if (free_.size() < kKeep) {
    free_.emplace_back(buffer, capacity);
    return;
  }
  std::free(buffer);
}

std::shared_ptr<std::uint8_t[]> BufferPool::adopt(std::uint8_t* buffer, std::size_t capacity) {
  return std::shared_ptr<std::uint8_t[]>(buffer, [pool = shared_from_this(), capacity](std::uint8_t* b) { pool->put(b, capacity); });
}

BufferPool::~BufferPool() {
  for (auto& [b, n] : free_) std::free(b);
}

NodeSpec DdsSubscriber::spec() {
  return NodeSpec::make<Params>("Emits the ROS 2 messages of a DDS topic as packets, with their stamps (Cyclone DDS)")
      .describe("The message parameter picks the type on the wire and the output that carries it; see docs/dds.md.")
      .output(kImage)
      .output(kCameraInfo)
      .output(kRgbdCameraInfo)
      .output(kDetections)
      .output(kLocalisedObjects)
      .output(kPose)
      .output(kRobotState)
      .output(kMotionResult)
      .output(kGripperState);
}

DdsSubscriber::~DdsSubscriber() { stop(); }

void DdsSubscriber::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  endpoint_.open(cfg, params_.endpoint, false);
  conv_.frame_id = params_.frame_id;
  conv_.image_width = params_.image_width;
  conv_.image_height = params_.image_height;
  conv_.adopt_pixels = [pool = pool_](std::uint8_t* b, std::size_t capacity) { return pool->adopt(b, capacity); };
  auto qos = make_qos(endpoint_.qos);
  reader_ = dds_create_reader(endpoint_.participant->handle(), endpoint_.topic, qos.get(), nullptr);
  if (reader_ < 0) {
    const dds_return_t rc = reader_;
    reader_ = 0;
    cfg.fail("topic", "cannot create a DDS reader on " + endpoint_.describe() + ": " + dds_error_text(rc));
  }
  waitset_ = dds_create_waitset(endpoint_.participant->handle());
  condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
  if (waitset_ < 0 || condition_ < 0 || dds_waitset_attach(waitset_, condition_, 0) < 0)
    cfg.fail("topic", "cannot wait for samples on " + endpoint_.describe());
  // Pub/sub matching changes wake the waitset too, so the end of a publisher is seen at once.
  dds_set_status_mask(reader_, DDS_SUBSCRIPTION_MATCHED_STATUS);
  dds_waitset_attach(waitset_, reader_, 1);
  const std::size_t size = endpoint_.message->descriptor->m_size;
  samples_.resize(kBatch);
  infos_.resize(kBatch);
  for (void*& s : samples_) {
    s = dds_alloc(size);
    std::memset(s, 0, size);
  }
}

Status DdsSubscriber::start(Context& ctx) {
  if (endpoint_.system_clock) conv_.stamp_offset_ns = system_clock_offset_ns(ctx);
  started_ = std::chrono::steady_clock::now();
  return Status::ok();
}

void DdsSubscriber::emit(Context& ctx, Packet p) {
  const Timestamp now = ctx.now();
  if (emitted_ == 0) first_arrival_ = now;
  last_arrival_ = now;
  // Ages mean something on the real clock: on one host, or across hosts with clock: system.
  if (!ctx.deterministic() && ages_ns_.size() < 1000000) ages_ns_.push_back((now - p.timestamp()).count());
  if (const Image* im = p.try_get<Image>()) {
    image_bytes_ += im->size_bytes();
    last_image_bytes_ = im->size_bytes();
  }
  stamps_.add(p.timestamp().ns);
  switch (endpoint_.message->kind) {
    case MessageKind::kImage: ctx.forward(kImage, std::move(p)); break;
    case MessageKind::kCameraInfo: ctx.forward(kCameraInfo, std::move(p)); break;
    case MessageKind::kRgbdCameraInfo: ctx.forward(kRgbdCameraInfo, std::move(p)); break;
    case MessageKind::kDetection2DArray: ctx.forward(kDetections, std::move(p)); break;
    case MessageKind::kPoseStamped: ctx.forward(kPose, std::move(p)); break;
    case MessageKind::kLocalisedObjects: ctx.forward(kLocalisedObjects, std::move(p)); break;
    case MessageKind::kRobotState: ctx.forward(kRobotState, std::move(p)); break;
    case MessageKind::kMotionResult: ctx.forward(kMotionResult, std::move(p)); break;
    case MessageKind::kGripperState: ctx.forward(kGripperState, std::move(p)); break;
    case MessageKind::kDetection3DArray:
    case MessageKind::kJointState: break;  // refused in configure
  }
  ++emitted_;
}

void DdsSubscriber::release_samples(std::size_t from, std::size_t to) {
  const auto* desc = endpoint_.message->descriptor;
  for (std::size_t i = from; i < to; ++i) {
    dds_sample_free(samples_[i], desc, DDS_FREE_CONTENTS);
    std::memset(samples_[i], 0, desc->m_size);
  }
}

void DdsSubscriber::lend_buffers(std::uint32_t slots) {
  if (last_image_bytes_ == 0) return;
  for (std::uint32_t i = 0; i < slots; ++i) {
    auto& m = *static_cast<sensor_msgs_msg_dds__Image_*>(samples_[i]);
    if (m.data._buffer != nullptr) continue;
    std::size_t cap = 0;
    m.data._buffer = pool_->get(last_image_bytes_, cap);
    if (m.data._buffer == nullptr) return;
    m.data._maximum = static_cast<std::uint32_t>(cap);
    m.data._length = 0;
    m.data._release = true;
  }
}

void DdsSubscriber::log_summary(Context& ctx) {
  if (summary_logged_) return;
  summary_logged_ = true;
  std::string line = fmt::format("received {} samples from {}; {}", emitted_, endpoint_.describe(), stamps_.str());
  if (emitted_ > 1) {
    const double span_s = (last_arrival_ - first_arrival_).count() * 1e-9;
    if (span_s > 0) {
      line += fmt::format("; {:.1f} samples/s", static_cast<double>(emitted_ - 1) / span_s);
      if (image_bytes_ > 0)
        line += fmt::format(", {:.1f} MB/s", static_cast<double>(image_bytes_) * (emitted_ - 1) / emitted_ / span_s / 1e6);
    }
  }
  if (!ages_ns_.empty()) {
    std::vector<std::int64_t> a = ages_ns_;
    std::sort(a.begin(), a.end());
    auto q = [&](double f) { return static_cast<double>(a[static_cast<std::size_t>(f * static_cast<double>(a.size() - 1))]) * 1e-3; };
    line += fmt::format("; age on arrival [us]: min {:.0f}, median {:.0f}, p90 {:.0f}, p99 {:.0f}, max {:.0f}", q(0), q(0.5),
                        q(0.9), q(0.99), q(1.0));
  }
  ctx.log(LogLevel::kInfo, line);
}

Status DdsSubscriber::process(Context& ctx) {
  if (ctx.stop_requested()) {
    log_summary(ctx);
    return Status::end_of_stream();
  }
  const bool bounded = params_.count > 0;
  const std::uint32_t room =
      bounded ? static_cast<std::uint32_t>(std::min<std::int64_t>(kBatch, params_.count - emitted_)) : kBatch;
  if (endpoint_.message->kind == MessageKind::kImage) lend_buffers(room);
  const dds_return_t n = dds_take(reader_, samples_.data(), infos_.data(), room, room);
  if (n < 0) return Status::error("reading " + endpoint_.describe() + " failed: " + dds_error_text(n));
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos_[i].valid_data) continue;
    try {
      emit(ctx, packet_from_sample(endpoint_.message->kind, samples_[i], conv_, sequence_++));
    } catch (const std::exception& e) {
      release_samples(0, static_cast<std::size_t>(n));
      return Status::error(std::string(endpoint_.message->ros_type) + " on " + endpoint_.dds_topic + ": " + e.what());
    }
  }
  release_samples(0, static_cast<std::size_t>(n));
  if (bounded && emitted_ >= params_.count) {
    log_summary(ctx);
    return Status::end_of_stream();
  }
  if (n > 0) return Status::ok();

  dds_subscription_matched_status_t st{};
  dds_get_subscription_matched_status(reader_, &st);
  if (st.current_count > 0 || st.total_count > 0 || emitted_ > 0) matched_once_ = true;
  if (params_.end_with_publisher && matched_once_ && st.current_count == 0) {
    // Every publisher has gone and the reader is empty: what they sent has been emitted (reliable) or lost.
    log_summary(ctx);
    return Status::end_of_stream();
  }
  // Real time, also in a deterministic run: the other side is another process.
  if (!matched_once_ && params_.timeout_s > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() > params_.timeout_s)
    return Status::error("no publisher on " + endpoint_.describe() + " within timeout_s = " + fmt::format("{}", params_.timeout_s) +
                         " s: is the other side running, on the same domain, interface, message type and QoS?");
  dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(50));
  return Status::ok();
}

void DdsSubscriber::stop() {
  if (!samples_.empty() && endpoint_.message != nullptr) {
    release_samples(0, samples_.size());
    for (void* s : samples_) dds_free(s);
  }
  samples_.clear();
  if (waitset_ > 0) dds_delete(waitset_);
  if (reader_ > 0) dds_delete(reader_);  // deletes the read condition too
  waitset_ = reader_ = condition_ = 0;
  endpoint_.close();
}

}  // namespace pipekit::dds
