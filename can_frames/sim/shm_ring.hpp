// A single-producer single-consumer ring of variable-length records in shared memory, for the
// built-in bus's messages between one client and the daemon. Never allocates, never blocks:
// a push that does not fit returns false.
//
// Layout: positions count bytes since the start (64-bit, never wrap); a record is an 8-byte
// header (its length) and its bytes padded to 8, and never straddles the end of the data area:
// a record that would is preceded by a skip marker. Each side keeps the index it owns in
// private memory and only publishes it, so a peer that scribbles on the shared indices cannot
// make the daemon read out of bounds (the reader also validates every record).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace zenith::can::sim {

struct RingIndices {
  alignas(64) std::atomic<std::uint64_t> head{0};  ///< consumer: bytes consumed
  alignas(64) std::atomic<std::uint64_t> tail{0};  ///< producer: bytes published
};

/// Bytes a record of `len` bytes occupies (header and padding).
constexpr std::size_t ring_record_size(std::size_t len) noexcept {
  return 8 + ((len + 7) & ~std::size_t{7});
}

class RingWriter {
 public:
  RingWriter() = default;
  /// `capacity`: a power of two ≥ 64, the size of `data`.
  RingWriter(RingIndices* indices, std::uint8_t* data, std::size_t capacity) noexcept;

  enum class Push : std::uint8_t { kOk, kFull, kCorrupt };
  /// Publishes one record if it fits with `reserve` bytes to spare. kCorrupt when the reader's
  /// published index is impossible (the reader's memory is not to be trusted).
  Push push(const void* bytes, std::size_t len, std::size_t reserve = 0) noexcept;

  /// Deterministic room: from now on, count only on the space the reader had freed when this
  /// was called (see SimBus: in virtual time the ring is empty when a client wakes, and what
  /// fits must not depend on how fast the daemon reads). unpin() goes back to the live index.
  void pin_reader_position() noexcept;
  void unpin() noexcept { pinned_ = false; }

  bool valid() const noexcept { return data_ != nullptr; }

 private:
  RingIndices* indices_ = nullptr;
  std::uint8_t* data_ = nullptr;
  std::uint64_t capacity_ = 0;
  std::uint64_t tail_ = 0;  // private copy of what we published
  std::uint64_t head_ = 0;  // last reader position seen (or pinned)
  bool pinned_ = false;
};

class RingReader {
 public:
  RingReader() = default;
  RingReader(RingIndices* indices, std::uint8_t* data, std::size_t capacity) noexcept;

  enum class Pop : std::uint8_t { kOk, kEmpty, kCorrupt };
  /// Copies the next record (at most `capacity` bytes of it are kept; longer is kCorrupt) and
  /// consumes it. `len` receives its length.
  Pop pop(void* out, std::size_t capacity, std::size_t& len) noexcept;
  bool has_data() const noexcept { return indices_->tail.load(std::memory_order_acquire) != head_; }
  bool valid() const noexcept { return data_ != nullptr; }

 private:
  RingIndices* indices_ = nullptr;
  std::uint8_t* data_ = nullptr;
  std::uint64_t capacity_ = 0;
  std::uint64_t head_ = 0;  // private copy of what we consumed
};

}  // namespace zenith::can::sim
