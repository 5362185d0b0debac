// Lines of an input file read through a fixed buffer: its memory does not grow with the file,
// nor with a line (a line longer than the bound keeps its first max_line_bytes and its length).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bench/cases/input_file.hpp"

namespace zenith::bench {

struct InputLine {
  std::string_view text;   ///< without the '\n'; at most max_line_bytes of it
  std::size_t bytes = 0;   ///< the whole line's length
  std::size_t number = 0;  ///< 1-based
  bool too_long() const noexcept { return bytes > text.size(); }
};

class LineReader {
 public:
  /// Reads `file`, which must outlive the reader.
  LineReader(InputFile& file, std::size_t max_line_bytes);

  /// The next line (a last line without '\n' too); false at the end. `line.text` is valid until
  /// the next call.
  bool next(InputLine& line);

  /// The bytes it holds, whatever it has read: the buffer and a long line's head.
  std::size_t footprint_bytes() const noexcept { return buffer_.capacity() + head_.capacity(); }

 private:
  InputFile& file_;
  std::size_t max_line_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  ///< unread bytes in buffer_
  std::string head_;                 ///< the first max_line_ bytes of a line too long
  std::size_t number_ = 0;
  bool eof_ = false;
};

}  // namespace zenith::bench
