#include "can_frames/sim/shm_ring.hpp"

#include <cstring>

namespace zenith::can::sim {
namespace {

constexpr std::uint32_t kSkipMarker = 0xFFFFFFFF;  // the rest of the data area is unused

}  // namespace

RingWriter::RingWriter(RingIndices* indices, std::uint8_t* data, std::size_t capacity) noexcept
    : indices_(indices), data_(data), capacity_(capacity) {
  tail_ = head_ = indices_->tail.load(std::memory_order_relaxed);
}

RingWriter::Push RingWriter::push(const void* bytes, std::size_t len,
                                  std::size_t reserve) noexcept {
  const std::uint64_t need = ring_record_size(len);
  const std::uint64_t pos = tail_ & (capacity_ - 1);
  const std::uint64_t skip = need > capacity_ - pos ? capacity_ - pos : 0;
  const std::uint64_t total = skip + need + reserve;
  if (total > capacity_) return Push::kFull;
  if (tail_ + total - head_ > capacity_) {
    if (!pinned_) {
      const std::uint64_t h = indices_->head.load(std::memory_order_acquire);
      if (h < head_ || h > tail_) return Push::kCorrupt;
      head_ = h;
    }
    if (tail_ + total - head_ > capacity_) return Push::kFull;
  }
  if (skip != 0) std::memcpy(data_ + pos, &kSkipMarker, sizeof(kSkipMarker));
  const std::uint64_t at = (tail_ + skip) & (capacity_ - 1);
  const std::uint32_t header[2] = {static_cast<std::uint32_t>(len), 0};
  std::memcpy(data_ + at, header, sizeof(header));
  std::memcpy(data_ + at + 8, bytes, len);
  tail_ += skip + need;
  indices_->tail.store(tail_, std::memory_order_release);
  return Push::kOk;
}

void RingWriter::pin_reader_position() noexcept {
  const std::uint64_t h = indices_->head.load(std::memory_order_acquire);
  if (h >= head_ && h <= tail_) head_ = h;
  pinned_ = true;
}

RingReader::RingReader(RingIndices* indices, std::uint8_t* data, std::size_t capacity) noexcept
    : indices_(indices), data_(data), capacity_(capacity) {
  head_ = indices_->head.load(std::memory_order_relaxed);
}

RingReader::Pop RingReader::pop(void* out, std::size_t capacity, std::size_t& len) noexcept {
  const std::uint64_t tail = indices_->tail.load(std::memory_order_acquire);
  if (tail == head_) return Pop::kEmpty;
  std::uint64_t available = tail - head_;
  if (available > capacity_ || available % 8 != 0) return Pop::kCorrupt;
  std::uint64_t pos = head_ & (capacity_ - 1);
  std::uint32_t header[2];
  std::memcpy(header, data_ + pos, sizeof(header));
  std::uint64_t skip = 0;
  if (header[0] == kSkipMarker) {
    skip = capacity_ - pos;
    if (skip + 8 > available) return Pop::kCorrupt;
    pos = 0;
    std::memcpy(header, data_, sizeof(header));
  }
  len = header[0];
  const std::uint64_t need = ring_record_size(len);
  if (len > capacity || skip + need > available || need > capacity_ - pos) return Pop::kCorrupt;
  std::memcpy(out, data_ + pos + 8, len);
  head_ += skip + need;
  indices_->head.store(head_, std::memory_order_release);
  return Pop::kOk;
}

}  // namespace zenith::can::sim
