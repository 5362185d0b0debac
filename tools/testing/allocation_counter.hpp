// Counts heap allocations made through the global operator new in a binary that links
// zenith_allocation_counter. Tests use it to prove that a real-time path allocates nothing:
//   const long before = zenith::testing::allocation_count();
//   ...real-time calls...
//   EXPECT_EQ(zenith::testing::allocation_count(), before);
#pragma once

namespace zenith::testing {

/// Allocations through operator new (all forms) since the program started.
long allocation_count() noexcept;

}  // namespace zenith::testing
