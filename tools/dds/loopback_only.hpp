// DDS reachable on loopback only. Cyclone binds its unicast receive sockets to the wildcard
// address (0.0.0.0) whatever its interface setting (0.10 has no option to bind them to the
// interface's address on Linux), so a datagram from another host would reach them. Binding
// each of the process's IP sockets to the loopback device (SO_BINDTODEVICE "lo") makes the
// kernel deliver to them only what arrives on loopback, and refuse to send anywhere else.
#pragma once

#include <string>

namespace zenith::dds {

/// Binds every IPv4 and IPv6 socket of this process that is not already bound to a device to
/// "lo"; returns how many it bound. Throws DdsError naming the socket when the kernel refuses.
/// Participant calls it after creating each participant (Cyclone opens its sockets then).
int confine_sockets_to_loopback();

/// Whether every IPv4 and IPv6 socket of this process takes traffic from loopback only: bound
/// to the "lo" device or to a loopback address. Empty when so; otherwise one line per socket
/// that does not ("fd 5: UDP 0.0.0.0:7410, no device").
std::string sockets_open_beyond_loopback();

}  // namespace zenith::dds
