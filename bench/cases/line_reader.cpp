#include "bench/cases/line_reader.hpp"

#include <algorithm>
#include <cstring>

namespace zenith::bench {
namespace {

constexpr std::size_t kReadChunk = 64 * 1024;

}  // namespace

LineReader::LineReader(InputFile& file, std::size_t max_line_bytes)
    : file_(file), max_line_(max_line_bytes), buffer_(std::max(kReadChunk, 2 * max_line_bytes)) {
  head_.reserve(max_line_);
}

bool LineReader::next(InputLine& line) {
  bool too_long = false;
  std::size_t bytes = 0;  // of a line too long, before begin_
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (newline != nullptr || (eof_ && (end_ > begin_ || too_long))) {
      const std::size_t length =
          newline != nullptr ? static_cast<std::size_t>(newline - start) : end_ - begin_;
      ++number_;
      if (too_long) {
        line = {head_, bytes + length, number_};
      } else {
        line = {std::string_view(start, std::min(length, max_line_)), length, number_};
      }
      begin_ = newline != nullptr ? begin_ + length + 1 : end_;
      return true;
    }
    if (eof_) return false;
    // No end of line in the buffer: keep the head of a line too long, else make room.
    const std::size_t pending = end_ - begin_;
    if (too_long) {
      bytes += pending;
      begin_ = end_ = 0;
    } else if (pending > max_line_) {
      head_.assign(start, max_line_);
      too_long = true;
      bytes = pending;
      begin_ = end_ = 0;
    } else {
      std::memmove(buffer_.data(), start, pending);
      begin_ = 0;
      end_ = pending;
    }
    const std::size_t got = file_.read(buffer_.data() + end_, buffer_.size() - end_);
    if (got == 0) eof_ = true;
    end_ += got;
  }
}

}  // namespace zenith::bench
