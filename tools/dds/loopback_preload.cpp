// LD_PRELOAD shim for the third-party DDS programs the bench starts beside a case (ddsperf as a
// load): every IPv4 and IPv6 socket they open is bound to the loopback device at once, as
// confine_sockets_to_loopback does in Zenith's own processes. Built without sanitizers: it is
// loaded into programs that are not.
#include <dlfcn.h>
#include <errno.h>
#include <sys/socket.h>
#include <unistd.h>

extern "C" int socket(int domain, int type, int protocol) {
  using SocketFn = int (*)(int, int, int);
  static const auto real = reinterpret_cast<SocketFn>(dlsym(RTLD_NEXT, "socket"));
  if (real == nullptr) {
    errno = ENOSYS;
    return -1;
  }
  const int fd = real(domain, type, protocol);
  if (fd < 0 || (domain != AF_INET && domain != AF_INET6)) return fd;
  static const char kLoopback[] = "lo";
  if (setsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, kLoopback, sizeof(kLoopback) - 1) != 0) {
    const int why = errno;
    close(fd);
    errno = why;  // no socket rather than one open to every interface
    return -1;
  }
  return fd;
}
