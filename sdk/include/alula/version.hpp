// SDK version and the toolchain tags a plugin records in its manifest. The loader
// compares tags and only warns on differences: nothing of std:: or Eigen crosses the
// boundary, so they cannot break it; they help explain a misbehaving plugin.
#pragma once

#include <Eigen/Core>

#define ALULA_SDK_VERSION "0.1.0"

#define ALULA_DETAIL_STR2(x) #x
#define ALULA_DETAIL_STR(x) ALULA_DETAIL_STR2(x)

#if defined(__clang__)
#define ALULA_DETAIL_COMPILER \
  "clang-" ALULA_DETAIL_STR(__clang_major__) "." ALULA_DETAIL_STR(__clang_minor__)
#elif defined(__GNUC__)
#define ALULA_DETAIL_COMPILER                             \
  "gcc-" ALULA_DETAIL_STR(__GNUC__) "." ALULA_DETAIL_STR( \
      __GNUC_MINOR__) "." ALULA_DETAIL_STR(__GNUC_PATCHLEVEL__)
#else
#define ALULA_DETAIL_COMPILER "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define ALULA_DETAIL_CXX11_ABI ALULA_DETAIL_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define ALULA_DETAIL_CXX11_ABI "n/a"
#endif

#if defined(EIGEN_VECTORIZE_AVX512)
#define ALULA_DETAIL_EIGEN_SIMD "avx512"
#elif defined(EIGEN_VECTORIZE_AVX)
#define ALULA_DETAIL_EIGEN_SIMD "avx"
#elif defined(EIGEN_VECTORIZE_SSE2)
#define ALULA_DETAIL_EIGEN_SIMD "sse2"
#else
#define ALULA_DETAIL_EIGEN_SIMD "none"
#endif

// "key=value;..." as stored in alula_manifest.toolchain.
#define ALULA_TOOLCHAIN_TAGS \
  "compiler=" ALULA_DETAIL_COMPILER ";cxx11_abi=" ALULA_DETAIL_CXX11_ABI                 \
  ";eigen=" ALULA_DETAIL_STR(EIGEN_WORLD_VERSION) "." ALULA_DETAIL_STR(                  \
      EIGEN_MAJOR_VERSION) "." ALULA_DETAIL_STR(EIGEN_MINOR_VERSION) ";eigen_max_align=" \
      ALULA_DETAIL_STR(EIGEN_MAX_ALIGN_BYTES) ";eigen_simd=" ALULA_DETAIL_EIGEN_SIMD
