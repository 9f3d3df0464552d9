#pragma once
// A capture system's own protocol as a source of MarkerFrames inside usolver-live, beside the
// ZeroMQ one: natnet://HOST[:PORT][?...] (OptiTrack Motive) and qtm://HOST[:PORT] (Qualisys QTM).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "usolver/wire/marker_frame.hpp"

namespace usolver {

/// Totals since the source opened; every packet that does not become frames is in one of them.
struct CaptureCounters {
  std::uint64_t packets = 0;        ///< datagrams or TCP packets received from the server
  std::uint64_t malformed = 0;      ///< truncated, unknown or inconsistent packets, skipped
  std::uint64_t frames = 0;         ///< capture frames decoded (each may hold several subjects)
  std::uint64_t out_of_order = 0;   ///< frames older than the newest one, dropped by frame number
  std::uint64_t lost = 0;           ///< frames missing between consecutive frame numbers (lost packets)
  std::uint64_t without_names = 0;  ///< frames that came before the server said its marker names
  std::uint64_t reconnects = 0;     ///< server restarts followed (a new session after silence)
  std::uint64_t model_changes = 0;  ///< new model definitions or label lists taken
};

/// What a Status says of the source.
enum class CaptureState : std::uint8_t { connecting, streaming, silent };
std::string_view to_string(CaptureState s) noexcept;

/// Silence after which a source counts as silent and starts reconnecting.
inline constexpr std::chrono::milliseconds capture_silence{1000};

class CaptureSource {
 public:
  virtual ~CaptureSource() = default;
  /// Waits up to `timeout` for the server, answers it, and appends the MarkerFrames decoded (one
  /// per subject of each capture frame) to `out`. capture_time_ns is on the host's wall clock: the
  /// receive time, less the server's own exposure-to-transmit interval where it sends one (NatNet).
  /// Never throws on what the server sends: bad packets are counted and logged, rate-limited.
  virtual void poll(std::vector<MarkerFrame>& out, std::chrono::milliseconds timeout) = 0;

  CaptureCounters counters() const noexcept;
  CaptureState state() const noexcept;
  /// Milliseconds since the server last sent anything (since opening when it never did).
  std::uint64_t silent_ms() const noexcept;
  const std::string& url() const noexcept { return url_; }

 protected:
  explicit CaptureSource(std::string url);
  /// Frame-number bookkeeping: false when `frame` is older than the newest (dropped); counts gaps;
  /// a jump back by more than `restart_after` frames is a new session, not disorder.
  bool admit_frame_number(std::int64_t frame, std::int64_t restart_after = 1000) noexcept;
  void forget_frame_numbers() noexcept { have_newest_ = false; }
  void heard_from_server() noexcept;

  struct Totals {
    std::atomic<std::uint64_t> packets{0}, malformed{0}, frames{0}, out_of_order{0}, lost{0}, without_names{0},
        reconnects{0}, model_changes{0};
  } totals_;

 private:
  std::string url_;
  std::atomic<std::uint64_t> last_heard_ns_;
  std::atomic<bool> ever_heard_{false};
  std::int64_t newest_ = 0;
  bool have_newest_ = false;
};

/// Options a capture URL does not carry.
struct CaptureOptions {
  std::string subject;  ///< QTM: the subject of labels without a "Subject:" prefix ("" = "qtm")
};

/// True for natnet:// and qtm:// URLs.
bool is_capture_url(std::string_view url) noexcept;
/// Opens the client for a natnet:// or qtm:// URL; throws BadInputError on a malformed URL and
/// BindError when its sockets cannot be made. Connecting happens in poll(), and goes on retrying.
std::unique_ptr<CaptureSource> open_capture_source(const std::string& url, const CaptureOptions& options = {});

}  // namespace usolver
