#include "tools/process/heap_trimmer.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <unistd.h>

#include <cstdio>

namespace zenith::process {

std::size_t resident_bytes() noexcept {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char text[128];
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return 0;
  text[n] = '\0';
  unsigned long size_pages = 0, resident_pages = 0;
  if (std::sscanf(text, "%lu %lu", &size_pages, &resident_pages) != 2) return 0;
  return static_cast<std::size_t>(resident_pages) *
         static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

void print_heap_trims(const char* program, const HeapTrimmerStats& stats) {
  std::fprintf(stderr, "%s: heap: %llu trims gave back %llu kB (%llu checks)\n", program,
               static_cast<unsigned long long>(stats.trims),
               static_cast<unsigned long long>(stats.released_bytes >> 10),
               static_cast<unsigned long long>(stats.checks));
}

HeapTrimmer::HeapTrimmer(HeapTrimmerOptions options) : options_(options) {
  ::mallopt(M_ARENA_MAX, 1);
  baseline_ = resident_bytes();
  thread_ = std::thread([this] { run(); });
}

HeapTrimmer::~HeapTrimmer() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

HeapTrimmerStats HeapTrimmer::stats() const noexcept {
  return {checks_.load(), trims_.load(), released_.load()};
}

bool HeapTrimmer::check_once() noexcept {
  std::lock_guard guard(check_mutex_);
  checks_.fetch_add(1, std::memory_order_relaxed);
  const std::size_t before = resident_bytes();
  if (before == 0) return false;  // no /proc: nothing to judge by
  if (!trim_due(before, baseline_, options_.slack_bytes)) {
    if (before < baseline_) baseline_ = before;  // memory given back by other means
    return false;
  }
  ::malloc_trim(0);
  const std::size_t after = resident_bytes();
  trims_.fetch_add(1, std::memory_order_relaxed);
  if (after != 0 && after < before) released_.fetch_add(before - after, std::memory_order_relaxed);
  baseline_ = after != 0 ? after : before;
  return true;
}

void HeapTrimmer::run() noexcept {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, options_.period, [this] { return stop_; })) {
    lock.unlock();
    check_once();
    lock.lock();
  }
}

}  // namespace zenith::process
