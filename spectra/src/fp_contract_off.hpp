// Included by the banded solvers that must round like LAPACK's reference loops (or like the
// kernels' own scalar order): no implicit contraction of a * b + c into an FMA for the rest of
// the file. GCC contracts by default in C++ whenever the target has FMA (an AVX2 region,
// -march=native); wanted FMAs are written as intrinsics. Include it after the other headers.
#pragma once

#if defined(__clang__)
#pragma clang fp contract(off)
#else
#pragma GCC optimize("fp-contract=off")
#endif
