#pragma once
// FakeBoard: the gripper firmware's protocol (docs/gripper.md) on the master side of a pseudo-terminal,
// in a thread, with knobs for everything a real serial link does wrong. The client under test opens
// device() as if it were /dev/ttyACM0.
//
// Like an UNO, the board "boots" each time the port is opened: it waits banner_delay, prints its boot
// noise and banner, and forgets its angle. Independent of the library's parser on purpose: it is a
// second implementation of the specification, as the firmware is.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pipekit::gripper::testing {

struct FakeBoardOptions {
  int min_deg = 10;
  int max_deg = 170;
  bool send_banner = true;
  std::string banner;                          ///< empty: "READY gripper v1 min=<min_deg> max=<max_deg>"
  std::chrono::milliseconds banner_delay{20};  ///< after the port is opened
  std::string boot_noise;                      ///< raw bytes sent before the banner
  std::chrono::milliseconds reply_delay{0};
  int drop_first_replies = 0;      ///< the first N replies are never sent
  int drop_every_nth_reply = 0;    ///< 0: none; N: replies N, 2N, ... are never sent
  std::string noise_before_reply;  ///< raw bytes (lines, binary, anything) sent before every reply
  int sequence_offset = 0;         ///< added to the sequence number of every reply
  std::string garbage_reply;       ///< non-empty: sent instead of every reply
  int force_error = 0;             ///< non-zero: every command is answered "ERR #n <code> forced"
  bool silent = false;             ///< read everything, answer nothing (after the banner)
  int silent_after_replies = 0;    ///< non-zero: go silent after the Nth reply
  int reboot_after_replies = 0;    ///< non-zero: reboot after the Nth reply (as a brown-out does)
  std::chrono::milliseconds reboot_delay{150};  ///< a reboot's boot time: input is lost, then the banner
  int hang_up_after_replies = 0;   ///< non-zero: hang up when a command follows the Nth reply (cable pulled)
};

class FakeBoard {
 public:
  explicit FakeBoard(FakeBoardOptions options = {});
  ~FakeBoard();
  FakeBoard(const FakeBoard&) = delete;
  FakeBoard& operator=(const FakeBoard&) = delete;

  /// The slave side's path, e.g. "/dev/pts/7".
  [[nodiscard]] const std::string& device() const { return device_; }
  /// False when the pseudo-terminal could not be set up; error() says why.
  [[nodiscard]] bool ok() const { return master_ >= 0; }
  [[nodiscard]] const std::string& error() const { return error_; }

  /// Every line received from the host, without terminators, in order.
  [[nodiscard]] std::vector<std::string> received() const;
  /// The angle last moved to, -1 before the first move since boot.
  [[nodiscard]] int angle() const { return angle_.load(); }
  /// How many times the board has booted: the host opened the port, or a reboot.
  [[nodiscard]] int boots() const { return boots_.load(); }

  void set_silent(bool silent) { silent_.store(silent); }
  /// Sends bytes now, as they are (e.g. a banner mid-session).
  void send_raw(const std::string& bytes);
  /// Closes the master side: the host sees the device hang up.
  void hang_up();

 private:
  void run();
  void handle_line(const std::string& line);
  void reply(const std::string& text, bool with_checksum);
  void write_master(const std::string& bytes);

  FakeBoardOptions options_;
  int master_ = -1;
  std::string device_;
  std::string error_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> hang_up_{false};
  std::atomic<bool> silent_{false};
  std::atomic<bool> reboot_{false};  // set by reply(), carried out by run()
  std::atomic<int> angle_{-1};
  std::atomic<int> boots_{0};
  mutable std::mutex mutex_;
  std::vector<std::string> received_;
  std::vector<std::string> outbox_;  // from send_raw, written by the thread
  int replies_ = 0;
};

}  // namespace pipekit::gripper::testing
