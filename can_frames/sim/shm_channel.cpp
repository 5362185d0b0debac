#include "can_frames/sim/shm_channel.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstring>
#include <new>
#include <utility>

#include "can_frames/bus/bus.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::size_t kPage = 4096;
constexpr std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }
constexpr std::size_t kToDaemonOffset = round_up(sizeof(ChannelHeader), kPage);
constexpr std::size_t kToClientOffset = kToDaemonOffset + kToDaemonRingBytes;

static_assert((kToDaemonRingBytes & (kToDaemonRingBytes - 1)) == 0, "power of two");
static_assert((kToClientRingBytes & (kToClientRingBytes - 1)) == 0, "power of two");

std::uint8_t* at(const SharedMemory& mem, std::size_t offset) {
  return static_cast<std::uint8_t*>(mem.data()) + offset;
}

}  // namespace

SharedMemory SharedMemory::create(const char* what, std::size_t bytes, bool populate) {
  SharedMemory m;
  m.fd_ = ::memfd_create(what, MFD_CLOEXEC | MFD_ALLOW_SEALING);
  if (m.fd_ < 0) {
    throw BusError(
        fmt::format("zenith-canbus: cannot create shared memory for {} (memfd_create): {}", what,
                    std::strerror(errno)));
  }
  if (::ftruncate(m.fd_, static_cast<off_t>(bytes)) != 0 ||
      ::fcntl(m.fd_, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_SEAL) != 0) {
    throw BusError(fmt::format("zenith-canbus: cannot size shared memory for {} ({} bytes): {}",
                               what, bytes, std::strerror(errno)));
  }
  // Populated at once: a real-time client must not take a page fault per 4 KiB of frames as
  // its ring fills for the first time (measured: about 25 a second for the controller).
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                   MAP_SHARED | (populate ? MAP_POPULATE : 0), m.fd_, 0);
  if (p == MAP_FAILED) {
    throw BusError(fmt::format("zenith-canbus: cannot map shared memory for {} ({} bytes): {}",
                               what, bytes, std::strerror(errno)));
  }
  m.data_ = p;
  m.size_ = bytes;
  return m;
}

SharedMemory SharedMemory::map(int fd, std::size_t min_bytes, const std::string& what,
                               bool populate) {
  SharedMemory m;
  m.fd_ = fd;
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw BusError(
        fmt::format("{}: the bus's shared memory: fstat: {}", what, std::strerror(errno)));
  }
  const auto bytes = static_cast<std::size_t>(st.st_size);
  if (bytes < min_bytes) {
    throw BusError(fmt::format("{}: the bus's shared memory has {} bytes, expected at least {}",
                               what, bytes, min_bytes));
  }
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                   MAP_SHARED | (populate ? MAP_POPULATE : 0), fd, 0);
  if (p == MAP_FAILED) {
    throw BusError(fmt::format("{}: cannot map the bus's shared memory ({} bytes): {}", what, bytes,
                               std::strerror(errno)));
  }
  m.data_ = p;
  m.size_ = bytes;
  return m;
}

SharedMemory::~SharedMemory() { reset(); }

void SharedMemory::reset() noexcept {
  if (data_) ::munmap(data_, size_);
  data_ = nullptr;
  size_ = 0;
  close_fd();
}

SharedMemory::SharedMemory(SharedMemory&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      data_(std::exchange(o.data_, nullptr)),
      size_(std::exchange(o.size_, 0)) {}

SharedMemory& SharedMemory::operator=(SharedMemory&& o) noexcept {
  if (this != &o) {
    reset();
    fd_ = std::exchange(o.fd_, -1);
    data_ = std::exchange(o.data_, nullptr);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

void SharedMemory::close_fd() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::size_t channel_bytes() noexcept { return kToClientOffset + kToClientRingBytes; }

ChannelEnd init_channel_as_daemon(const SharedMemory& mem, std::int64_t spin_ns,
                                  std::int64_t timer_lead_ns) noexcept {
  auto* h = new (mem.data()) ChannelHeader;
  h->to_daemon_bytes = kToDaemonRingBytes;
  h->to_client_bytes = kToClientRingBytes;
  h->spin_ns = spin_ns;
  h->timer_lead_ns = timer_lead_ns;
  ChannelEnd end;
  end.header = h;
  end.out = RingWriter(&h->to_client, at(mem, kToClientOffset), kToClientRingBytes);
  end.in = RingReader(&h->to_daemon, at(mem, kToDaemonOffset), kToDaemonRingBytes);
  return end;
}

ChannelEnd open_channel_as_client(const SharedMemory& mem, const std::string& what) {
  auto* h = static_cast<ChannelHeader*>(mem.data());
  if (mem.size() < channel_bytes() || h->magic != kChannelMagic ||
      h->to_daemon_bytes != kToDaemonRingBytes || h->to_client_bytes != kToClientRingBytes) {
    throw BusError(
        fmt::format("{}: the bus's shared memory has an unexpected layout (a daemon of "
                    "another version?)",
                    what));
  }
  ChannelEnd end;
  end.header = h;
  end.out = RingWriter(&h->to_daemon, at(mem, kToDaemonOffset), kToDaemonRingBytes);
  end.in = RingReader(&h->to_client, at(mem, kToClientOffset), kToClientRingBytes);
  return end;
}

}  // namespace zenith::can::sim
