#pragma once
// An XCDR1 (plain CDR, little endian) encoder written from the OMG CDR rules, independent of Cyclone
// and of the plugin: each primitive aligned to its size (at most 8) from the start of the payload;
// strings as a uint32 length counting the terminating NUL, the bytes, the NUL; sequences as a uint32
// count and the elements; fixed arrays as the elements alone. The tests encode each message by hand
// from its ROS 2 definition with it and compare with what Cyclone writes from the plugin's sample.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include "messages.hpp"

namespace pipekit::dds::test {

/// XCDR version 1 (Cyclone's CDR_ENC_VERSION_1): what ROS 2 writes.
inline constexpr std::uint32_t kXcdr1 = 1;

class Cdr {
 public:
  Cdr& align(std::size_t n) {
    while (bytes_.size() % n != 0) bytes_.push_back(0);
    return *this;
  }
  template <class T>
  Cdr& put(T v) {
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  Cdr& u8(std::uint8_t v) { return put(v); }
  Cdr& boolean(bool v) { return put(static_cast<std::uint8_t>(v ? 1 : 0)); }
  Cdr& i32(std::int32_t v) { return put(v); }
  Cdr& u32(std::uint32_t v) { return put(v); }
  Cdr& u64(std::uint64_t v) { return put(v); }
  Cdr& f32(float v) { return put(v); }
  Cdr& f64(double v) { return put(v); }
  Cdr& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  Cdr& raw(const std::uint8_t* p, std::size_t n) {
    bytes_.insert(bytes_.end(), p, p + n);
    return *this;
  }
  // builtin_interfaces/Time + frame_id = std_msgs/Header
  Cdr& header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame) { return i32(sec).u32(nanosec).str(frame); }
  // geometry_msgs/Pose: Point (x y z), Quaternion (x y z w)
  Cdr& pose(double px, double py, double pz, double qx, double qy, double qz, double qw) {
    return f64(px).f64(py).f64(pz).f64(qx).f64(qy).f64(qz).f64(qw);
  }
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// What Cyclone writes for `sample` of type `desc`: the XCDR1 payload (without the 4-byte
/// encapsulation header), little endian.
inline std::vector<std::uint8_t> cyclone_cdr(const dds_topic_descriptor_t& desc, const void* sample) {
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, kXcdr1);
  dds_stream_writeLE(&os, static_cast<const char*>(sample), desc.m_ops);
  std::vector<std::uint8_t> out(os.x.m_buffer, os.x.m_buffer + os.x.m_index);
  dds_ostreamLE_fini(&os);
  return out;
}

/// Reads XCDR1 bytes back into a new sample of `desc` (free it with free_sample).
inline void* cyclone_read(const dds_topic_descriptor_t& desc, std::vector<std::uint8_t> bytes) {
  void* sample = dds_alloc(desc.m_size);
  std::memset(sample, 0, desc.m_size);
  std::uint32_t off = 0;
  if (dds_stream_normalize_data(reinterpret_cast<char*>(bytes.data()), &off, static_cast<std::uint32_t>(bytes.size()),
                                false, kXcdr1, desc.m_ops) == nullptr) {
    dds_free(sample);
    return nullptr;
  }
  dds_istream_t is;
  dds_istream_init(&is, static_cast<std::uint32_t>(bytes.size()), bytes.data(), kXcdr1);
  dds_stream_read(&is, static_cast<char*>(sample), desc.m_ops);
  dds_istream_fini(&is);
  return sample;
}

inline void free_sample(const dds_topic_descriptor_t& desc, void* sample) {
  dds_sample_free(sample, &desc, DDS_FREE_ALL);
}

/// The plugin's sample for `packet`, as Cyclone serialises it.
inline std::vector<std::uint8_t> encode(MessageKind kind, const Packet& packet, const Conversion& conv = {}) {
  std::vector<std::uint8_t> out;
  with_sample(kind, packet, conv, [&](const void* s) { out = cyclone_cdr(*message_info(kind).descriptor, s); });
  return out;
}

/// The packet the plugin makes of XCDR1 bytes of `kind` (as a subscriber would).
inline Packet decode(MessageKind kind, const std::vector<std::uint8_t>& bytes, const Conversion& conv = {}) {
  const auto& desc = *message_info(kind).descriptor;
  void* sample = cyclone_read(desc, bytes);
  if (sample == nullptr) throw std::runtime_error("Cyclone refuses the bytes as " + std::string(message_info(kind).ros_type));
  try {
    Packet p = packet_from_sample(kind, sample, conv, 0);
    free_sample(desc, sample);
    return p;
  } catch (...) {
    free_sample(desc, sample);
    throw;
  }
}

}  // namespace pipekit::dds::test
