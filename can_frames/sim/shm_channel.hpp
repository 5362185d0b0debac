// The built-in bus's shared-memory transport: what the daemon hands a client at connect.
//
// - The daemon's bell page: one Doorbell that every client rings (the daemon waits on this one
//   futex for all of them). Its `hint` flag says "a message waits on a Unix socket" (control
//   connections), so the daemon looks at its sockets at once instead of at its next poll; and
//   the bus's `waking` count (doorbell.hpp).
// - A channel per client: a header with the client's Doorbell, then two rings (client → daemon,
//   daemon → client) carrying the wire protocol's messages (WireMessage, wire_size bytes).
//
// Both are sealed memfds passed over the Unix socket with the WELCOME (SCM_RIGHTS); the socket
// stays open for liveness (a dead client shows as a hang-up) and for control messages.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "can_frames/sim/doorbell.hpp"
#include "can_frames/sim/shm_ring.hpp"

namespace zenith::can::sim {

inline constexpr std::uint32_t kChannelMagic = 0x4E41435A;  // "ZCAN"
inline constexpr std::size_t kToDaemonRingBytes = 256 * 1024;
inline constexpr std::size_t kToClientRingBytes = 512 * 1024;

struct BellPage {
  std::uint32_t magic = kChannelMagic;
  Doorbell bell;
  alignas(64) std::atomic<std::int32_t> waking{0};
  std::atomic<std::int32_t> daemon_cpu{-1};  ///< where the daemon last looked for work
};

struct ChannelHeader {
  std::uint32_t magic = kChannelMagic;
  std::uint32_t to_daemon_bytes = 0;
  std::uint32_t to_client_bytes = 0;
  std::int64_t spin_ns = 0;  ///< the daemon's advice for the client's waits
  /// Real time: how long before a frame's end of transmission the client stops sleeping and
  /// spins to it (the daemon's --timer-lead-us: a futex timeout fires late here).
  std::int64_t timer_lead_ns = 0;
  /// Rung by the daemon; its `hint` is unused.
  Doorbell client_bell;
  /// Where the client spins now, -1 when it does not.
  alignas(64) std::atomic<std::int32_t> spinning_cpu{-1};
  alignas(64) std::atomic<std::uint32_t> closed{0};  ///< the daemon dropped us or ended
  /// The daemon has messages the ring could not take: ring its bell after reading.
  std::atomic<std::uint32_t> backlog{0};
  RingIndices to_daemon;
  RingIndices to_client;
};

/// A shared mapping of a memfd, unmapped and closed with the object.
class SharedMemory {
 public:
  SharedMemory() = default;
  /// A new sealed memfd (it cannot shrink: a peer's ftruncate would make our reads fault) of
  /// `bytes`, mapped read-write and zeroed. Throws BusError naming `what` and the cause.
  /// Populated (every page present at once) unless told otherwise.
  static SharedMemory create(const char* what, std::size_t bytes, bool populate = true);
  /// Maps a memfd we were given; checks its size is at least `min_bytes`. Takes `fd`.
  static SharedMemory map(int fd, std::size_t min_bytes, const std::string& what,
                          bool populate = true);
  ~SharedMemory();
  SharedMemory(SharedMemory&& o) noexcept;
  SharedMemory& operator=(SharedMemory&& o) noexcept;

  int fd() const noexcept { return fd_; }
  void* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  /// Closes the descriptor and keeps the mapping (the daemon needs no fd after passing it on).
  void close_fd() noexcept;

 private:
  void reset() noexcept;
  int fd_ = -1;
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

/// One side's view of a channel: the header, its outgoing ring and its incoming ring.
struct ChannelEnd {
  ChannelHeader* header = nullptr;
  RingWriter out;
  RingReader in;
};

/// Bytes of a channel with the standard ring sizes.
std::size_t channel_bytes() noexcept;
/// Lays out a fresh channel in `mem` (from SharedMemory::create) and returns the daemon's end.
/// Ring sizes come from the constants, never from the (client-writable) header.
ChannelEnd init_channel_as_daemon(const SharedMemory& mem, std::int64_t spin_ns,
                                  std::int64_t timer_lead_ns) noexcept;
/// The client's end of a channel the daemon laid out. Throws BusError when it looks wrong.
ChannelEnd open_channel_as_client(const SharedMemory& mem, const std::string& what);

}  // namespace zenith::can::sim
