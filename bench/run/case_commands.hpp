// What a case's trajectory becomes on the controller's command topic (tools/dds/contract/acu.idl):
// point-to commands for fixed directions, steps and dwell points; one program track (0.5 s
// table) for everything that moves, an ephemeris's rows as they are. Times are case time (ns
// from case start). Nothing is left out: rows the mount cannot reach are the controller's to
// refuse or leave out (it says so when it accepts), and the bench's to judge.
#pragma once

#include <cstdint>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/command.hpp"

namespace zenith::bench {

std::vector<Command> commands_for(const TestCase& test_case);

/// After a controller restart at `now_ns`: the command in effect then (sent again, to apply at
/// `resume_ns`), followed by those still to come.
std::vector<Command> commands_after_restart(const std::vector<Command>& commands,
                                            std::int64_t now_ns, std::int64_t resume_ns);

}  // namespace zenith::bench
