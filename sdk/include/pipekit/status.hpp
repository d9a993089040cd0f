#pragma once
// Status: what process() and friends return on the data path. Exceptions are also accepted and caught
// by the engine at the node boundary; a Status is cheaper and says what happened.

#include <ostream>
#include <string>
#include <utility>

namespace pipekit {

class Status {
 public:
  enum class Code : unsigned char {
    kOk,           ///< carry on
    kEndOfStream,  ///< a source has nothing more to produce
    kError,        ///< the node failed; the engine applies the node's on_error policy
  };

  Status() = default;
  static Status ok() { return {}; }
  static Status end_of_stream() { return Status(Code::kEndOfStream, {}); }
  static Status error(std::string message) { return Status(Code::kError, std::move(message)); }

  [[nodiscard]] Code code() const { return code_; }
  [[nodiscard]] bool is_ok() const { return code_ == Code::kOk; }
  [[nodiscard]] bool is_end_of_stream() const { return code_ == Code::kEndOfStream; }
  [[nodiscard]] bool is_error() const { return code_ == Code::kError; }
  [[nodiscard]] const std::string& message() const { return message_; }
  /// Same code and message. With operator<< below, `EXPECT_EQ(node.run(), Status::ok())` prints the
  /// error's message when a test fails.
  friend bool operator==(const Status&, const Status&) = default;

 private:
  Status(Code c, std::string m) : code_(c), message_(std::move(m)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

/// "ok", "end of stream", or "error: " and the message.
inline std::ostream& operator<<(std::ostream& os, const Status& s) {
  switch (s.code()) {
    case Status::Code::kOk:
      return os << "ok";
    case Status::Code::kEndOfStream:
      return os << "end of stream";
    case Status::Code::kError:
      break;
  }
  return os << "error: " << s.message();
}

}  // namespace pipekit
