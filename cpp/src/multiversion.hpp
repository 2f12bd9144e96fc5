/// @file multiversion.hpp (private)
/// Function multi-versioning for the translation units on plain doubles (sweep_kernel.cpp,
/// profile_kernel.cpp): on x86-64 with GCC or Clang a function marked TETRAJ_CLONES is compiled for
/// x86-64-v4 (AVX-512), x86-64-v3 (AVX2 + FMA) and the baseline, and the best one the CPU supports is
/// called (resolved once, at load time). Only these files, which include no Eigen or KDL header, use it:
/// no differently compiled copies of Eigen's or KDL's inline functions can meet at link time. The default
/// build stays portable (no -march flag). Two machines that run different versions may differ in the last
/// bits (FMA contraction); one machine gives the same bits for any thread count.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(TETRAJ_NO_MULTIVERSIONING)
#define TETRAJ_HAVE_CLONES 1
#define TETRAJ_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define TETRAJ_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#define TETRAJ_TARGET_V4 __attribute__((target("arch=x86-64-v4")))
#else
#define TETRAJ_HAVE_CLONES 0
#define TETRAJ_CLONES
#endif
