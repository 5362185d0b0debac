#include "can_frames/log/log_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "can_frames/log/frame_text.hpp"
#include "can_frames/log/log_timestamp.hpp"

namespace zenith::can {

LogWriter::LogWriter(std::FILE* out, LogWriterOptions options) : file_(out), options_(options) {}

LogWriter::LogWriter(std::ostream& out, LogWriterOptions options)
    : stream_(&out), options_(options) {}

LogWriter::LogWriter(const std::filesystem::path& path, LogWriterOptions options)
    : file_(std::fopen(path.c_str(), "w")), owns_file_(true), options_(options) {
  if (file_ == nullptr) {
    throw std::runtime_error(
        fmt::format("cannot create log {}: {}", path.string(), std::strerror(errno)));
  }
}

LogWriter::~LogWriter() {
  flush();
  if (owns_file_) std::fclose(file_);
}

bool LogWriter::put(std::string_view text) {
  if (file_ != nullptr) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) ok_ = false;
  } else {
    stream_->write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!*stream_) ok_ = false;
  }
  return ok_;
}

bool LogWriter::write(std::int64_t t_ns, std::string_view iface, const CanFrame& frame) {
  const LogTimestampText t = format_log_timestamp(t_ns);
  const FrameText f = format_frame_text(frame);
  // One line, one write: the stdio calls' locking cost more than the formatting. A line too
  // long for the buffer (a long interface name) goes in its parts.
  const std::string_view parts[] = {t.view(), " ", iface, " ", f.view(), "\n"};
  char line[128];
  std::size_t n = 0;
  for (const std::string_view p : parts) n += p.size();
  if (n <= sizeof(line)) {
    n = 0;
    for (const std::string_view p : parts) {
      std::memcpy(line + n, p.data(), p.size());
      n += p.size();
    }
    put(std::string_view(line, n));
  } else {
    for (const std::string_view p : parts) put(p);
  }
  ++lines_;
  // Flush the first line at once (a reader sees the log has started), then every interval; a
  // log time that goes backwards (several sources) restarts the interval.
  // (The difference is taken unsigned: exact for t_ns >= last, and free of overflow.)
  if (!flushed_once_ || options_.flush_interval_ns <= 0 || t_ns < last_flush_t_ns_ ||
      static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(last_flush_t_ns_) >=
          static_cast<std::uint64_t>(options_.flush_interval_ns)) {
    flushed_once_ = true;
    last_flush_t_ns_ = t_ns;
    flush();
  }
  return ok_;
}

bool LogWriter::flush() {
  if (file_ != nullptr) {
    if (std::fflush(file_) != 0) ok_ = false;
  } else {
    stream_->flush();
    if (!*stream_) ok_ = false;
  }
  return ok_;
}

}  // namespace zenith::can
