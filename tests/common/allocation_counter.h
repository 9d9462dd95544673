// Counts every operator new in the test program (FMU libraries loaded into it included), so a
// test can show that a per-step path allocates nothing. Linking lifeline_test_allocations
// replaces the global operator new and delete.
#pragma once

namespace lifeline::testing {

long allocation_count();

}  // namespace lifeline::testing
