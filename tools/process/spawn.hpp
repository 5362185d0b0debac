// Starting a child program without fork's cost. fork() copies the page tables of a large,
// multithreaded parent (the bench: 0.6-0.8 ms a child) and write-protects every page it has, so
// that each page the parent writes afterwards faults once: 2 500 faults of 8-10 µs for each Monte
// Carlo draw, whose three children (bus, plant, controller) wrote-protect the recording buffers
// anew. spawn() shares the parent's memory with the child until it calls exec (clone with
// CLONE_VM | CLONE_VFORK, as posix_spawn does), and does what the bench needs before exec, which
// posix_spawn cannot: the parent-death signal. The child makes raw system calls only.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace zenith::process {

struct SpawnSpec {
  /// The program: a path, or a name without a slash looked up in PATH (by the parent).
  std::string program;
  /// argv[1..]; argv[0] is `program`.
  std::vector<std::string> args;
  /// Added to the parent's environment ("NAME=value").
  std::vector<std::string> extra_env;
  /// The child's stderr (created 0644); empty: the parent's.
  std::string stderr_path;
  bool append_stderr = false;
  /// A descriptor of the parent's (above 2, close-on-exec or not) the child gets as its fd 3,
  /// not close-on-exec: a listening socket handed to a daemon. -1: none.
  int pass_fd = -1;
};

/// Starts `spec.program` and returns its pid. In the child, before exec: the parent's signal
/// handlers back to their defaults and the calling thread's signal mask (as fork gives it), the
/// parent-death signal SIGTERM (tied to the calling thread, as with fork), stderr redirected,
/// `pass_fd` made fd 3, every other descriptor above 2 closed. A program that cannot be executed
/// (or a parent that died first) ends the child with status 127. Throws std::system_error when no
/// child can be made.
pid_t spawn(const SpawnSpec& spec);

}  // namespace zenith::process
