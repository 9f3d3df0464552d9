#include "usolver/capture/capture_source.hpp"

#include "usolver/capture/capture_url.hpp"
#include "usolver/capture/natnet_client.hpp"
#include "usolver/capture/qtm_client.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"

namespace usolver {

std::string_view to_string(CaptureState s) noexcept {
  switch (s) {
    case CaptureState::connecting: return "connecting";
    case CaptureState::streaming: return "streaming";
    case CaptureState::silent: return "silent";
  }
  return "unknown";
}

CaptureSource::CaptureSource(std::string url) : url_(std::move(url)), last_heard_ns_(monotonic_ns()) {}

CaptureCounters CaptureSource::counters() const noexcept {
  CaptureCounters c;
  c.packets = totals_.packets;
  c.malformed = totals_.malformed;
  c.frames = totals_.frames;
  c.out_of_order = totals_.out_of_order;
  c.lost = totals_.lost;
  c.without_names = totals_.without_names;
  c.reconnects = totals_.reconnects;
  c.model_changes = totals_.model_changes;
  return c;
}

std::uint64_t CaptureSource::silent_ms() const noexcept { return (monotonic_ns() - last_heard_ns_.load()) / 1'000'000; }

CaptureState CaptureSource::state() const noexcept {
  if (!ever_heard_) return CaptureState::connecting;
  return silent_ms() > static_cast<std::uint64_t>(capture_silence.count()) ? CaptureState::silent : CaptureState::streaming;
}

void CaptureSource::heard_from_server() noexcept {
  last_heard_ns_ = monotonic_ns();
  ever_heard_ = true;
}

bool CaptureSource::admit_frame_number(std::int64_t frame, std::int64_t restart_after) noexcept {
  if (have_newest_ && frame <= newest_ && newest_ - frame <= restart_after) {
    ++totals_.out_of_order;
    return false;
  }
  if (have_newest_ && frame > newest_ + 1) totals_.lost += static_cast<std::uint64_t>(frame - newest_ - 1);
  newest_ = frame;
  have_newest_ = true;
  return true;
}

bool is_capture_url(std::string_view url) noexcept { return url.rfind("natnet://", 0) == 0 || url.rfind("qtm://", 0) == 0; }

std::unique_ptr<CaptureSource> open_capture_source(const std::string& url, const CaptureOptions& options) {
  if (url.rfind("natnet://", 0) == 0) return std::make_unique<NatNetClient>(url, parse_natnet_url(url));
  if (url.rfind("qtm://", 0) == 0) return std::make_unique<QtmClient>(url, parse_qtm_url(url, options));
  throw BadInputError("'" + url + "': expected natnet://HOST[:PORT] or qtm://HOST[:PORT]");
}

}  // namespace usolver
