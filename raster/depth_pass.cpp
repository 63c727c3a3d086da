#include "depth_pass.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace spanshade::raster::detail {
namespace {

void depth_id_scalar(float* depth, std::uint32_t* ids, int count, float z0, float dz, std::uint32_t id) {
  for (int i = 0; i < count; ++i) {
    const float z = z0 + static_cast<float>(i) * dz;
    if (z < depth[i]) {
      depth[i] = z;
      ids[i] = id;
    }
  }
}

std::uint64_t depth_test64_scalar(float* depth, int n, int i0, float z0, float dz) {
  std::uint64_t m = 0;
  for (int k = 0; k < n; ++k) {
    const float z = z0 + static_cast<float>(i0 + k) * dz;
    if (z < depth[k]) {
      depth[k] = z;
      m |= std::uint64_t{1} << k;
    }
  }
  return m;
}

std::uint64_t match64_scalar(const std::uint32_t* ids, int n, std::uint32_t id) {
  std::uint64_t m = 0;
  for (int k = 0; k < n; ++k) m |= std::uint64_t{ids[k] == id} << k;
  return m;
}

void fill32_scalar(std::uint32_t* p, std::size_t n, std::uint32_t v) {
  for (std::size_t i = 0; i < n; ++i) p[i] = v;
}

constexpr DepthOps kScalar = {depth_id_scalar, depth_test64_scalar, match64_scalar, fill32_scalar};

#if defined(__x86_64__) || defined(__i386__)
#define SPANSHADE_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl")))
#define SPANSHADE_AVX2 __attribute__((target("avx2")))

SPANSHADE_AVX512 inline __m512 depth16(int i, float z0, float dz) {
  // float(i) + k is exact (i < 2^24), the same value as float(i + k).
  const __m512 lane = _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512 index = _mm512_add_ps(_mm512_set1_ps(static_cast<float>(i)), lane);
  return _mm512_add_ps(_mm512_set1_ps(z0), _mm512_mul_ps(index, _mm512_set1_ps(dz)));
}
SPANSHADE_AVX512 inline __mmask16 live16(int left) {
  return left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1);
}

SPANSHADE_AVX512 void depth_id_avx512(float* depth, std::uint32_t* ids, int count, float z0, float dz,
                                      std::uint32_t id) {
  const __m512i vid = _mm512_set1_epi32(static_cast<int>(id));
  for (int i = 0; i < count; i += 16) {
    const __mmask16 live = live16(count - i);
    const __m512 z = depth16(i, z0, dz);
    const __mmask16 nearer = _mm512_mask_cmp_ps_mask(live, z, _mm512_maskz_loadu_ps(live, depth + i), _CMP_LT_OQ);
    _mm512_mask_storeu_ps(depth + i, nearer, z);
    _mm512_mask_storeu_epi32(ids + i, nearer, vid);
  }
}

SPANSHADE_AVX512 std::uint64_t depth_test64_avx512(float* depth, int n, int i0, float z0, float dz) {
  std::uint64_t m = 0;
  for (int k = 0; k < n; k += 16) {
    const __mmask16 live = live16(n - k);
    const __m512 z = depth16(i0 + k, z0, dz);
    const __mmask16 nearer = _mm512_mask_cmp_ps_mask(live, z, _mm512_maskz_loadu_ps(live, depth + k), _CMP_LT_OQ);
    _mm512_mask_storeu_ps(depth + k, nearer, z);
    m |= std::uint64_t{nearer} << k;
  }
  return m;
}

SPANSHADE_AVX512 std::uint64_t match64_avx512(const std::uint32_t* ids, int n, std::uint32_t id) {
  const __m512i vid = _mm512_set1_epi32(static_cast<int>(id));
  std::uint64_t m = 0;
  for (int k = 0; k < n; k += 16) {
    const __mmask16 live = live16(n - k);
    m |= std::uint64_t{_mm512_mask_cmpeq_epi32_mask(live, _mm512_maskz_loadu_epi32(live, ids + k), vid)} << k;
  }
  return m;
}

SPANSHADE_AVX512 void fill32_avx512(std::uint32_t* p, std::size_t n, std::uint32_t v) {
  const __m512i vv = _mm512_set1_epi32(static_cast<int>(v));
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) _mm512_storeu_si512(p + i, vv);
  if (i < n) _mm512_mask_storeu_epi32(p + i, static_cast<__mmask16>((1u << (n - i)) - 1), vv);
}

constexpr DepthOps kAvx512 = {depth_id_avx512, depth_test64_avx512, match64_avx512, fill32_avx512};

SPANSHADE_AVX2 inline __m256 depth8(int i, float z0, float dz) {
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 index = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(i)), lane);
  return _mm256_add_ps(_mm256_set1_ps(z0), _mm256_mul_ps(index, _mm256_set1_ps(dz)));
}
// All-ones in the lanes below `left` (< 8).
SPANSHADE_AVX2 inline __m256i live8(int left) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(left), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

// Full vectors blend and store (masked stores are slow on AMD); the tail uses masked loads and stores.
SPANSHADE_AVX2 void depth_id_avx2(float* depth, std::uint32_t* ids, int count, float z0, float dz, std::uint32_t id) {
  const __m256 vid = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(id)));
  int i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256 z = depth8(i, z0, dz);
    const __m256 d = _mm256_loadu_ps(depth + i);
    const __m256 nearer = _mm256_cmp_ps(z, d, _CMP_LT_OQ);
    _mm256_storeu_ps(depth + i, _mm256_blendv_ps(d, z, nearer));
    float* idf = reinterpret_cast<float*>(ids + i);
    _mm256_storeu_ps(idf, _mm256_blendv_ps(_mm256_loadu_ps(idf), vid, nearer));
  }
  if (i < count) {
    const __m256i live = live8(count - i);
    const __m256 z = depth8(i, z0, dz);
    const __m256 nearer =
        _mm256_and_ps(_mm256_cmp_ps(z, _mm256_maskload_ps(depth + i, live), _CMP_LT_OQ), _mm256_castsi256_ps(live));
    _mm256_maskstore_ps(depth + i, _mm256_castps_si256(nearer), z);
    _mm256_maskstore_ps(reinterpret_cast<float*>(ids + i), _mm256_castps_si256(nearer), vid);
  }
}

SPANSHADE_AVX2 std::uint64_t depth_test64_avx2(float* depth, int n, int i0, float z0, float dz) {
  std::uint64_t m = 0;
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    const __m256 z = depth8(i0 + k, z0, dz);
    const __m256 d = _mm256_loadu_ps(depth + k);
    const __m256 nearer = _mm256_cmp_ps(z, d, _CMP_LT_OQ);
    _mm256_storeu_ps(depth + k, _mm256_blendv_ps(d, z, nearer));
    m |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(nearer))) << k;
  }
  if (k < n) {
    const __m256i live = live8(n - k);
    const __m256 z = depth8(i0 + k, z0, dz);
    const __m256 nearer =
        _mm256_and_ps(_mm256_cmp_ps(z, _mm256_maskload_ps(depth + k, live), _CMP_LT_OQ), _mm256_castsi256_ps(live));
    _mm256_maskstore_ps(depth + k, _mm256_castps_si256(nearer), z);
    m |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(nearer))) << k;
  }
  return m;
}

SPANSHADE_AVX2 std::uint64_t match64_avx2(const std::uint32_t* ids, int n, std::uint32_t id) {
  const __m256i vid = _mm256_set1_epi32(static_cast<int>(id));
  std::uint64_t m = 0;
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    const __m256i eq = _mm256_cmpeq_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(ids + k)), vid);
    m |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(eq)))) << k;
  }
  if (k < n) {
    const __m256i live = live8(n - k);
    const __m256i v = _mm256_maskload_epi32(reinterpret_cast<const int*>(ids + k), live);
    const __m256i eq = _mm256_and_si256(_mm256_cmpeq_epi32(v, vid), live);
    m |= std::uint64_t(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(eq)))) << k;
  }
  return m;
}

SPANSHADE_AVX2 void fill32_avx2(std::uint32_t* p, std::size_t n, std::uint32_t v) {
  const __m256i vv = _mm256_set1_epi32(static_cast<int>(v));
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) _mm256_storeu_si256(reinterpret_cast<__m256i*>(p + i), vv);
  for (; i < n; ++i) p[i] = v;
}

constexpr DepthOps kAvx2 = {depth_id_avx2, depth_test64_avx2, match64_avx2, fill32_avx2};
#endif

}  // namespace

const DepthOps& depth_ops(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
  // The CPU check guards against a caller forcing an ISA through a Shader prepared elsewhere.
  if (isa == Isa::avx512 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl")) {
    return kAvx512;
  }
  if ((isa == Isa::avx512 || isa == Isa::avx2) && __builtin_cpu_supports("avx2")) return kAvx2;
#endif
  (void)isa;
  return kScalar;
}

}  // namespace spanshade::raster::detail
