#pragma once
// Whether two doubles are the same bits: the check of a SIMD form against its one-by-one loop,
// under which -0.0 differs from 0.0 and a NaN equals itself.
#include <cstring>

namespace remora::testing {

inline bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace remora::testing
