// Shared helpers of the kernel tests: the per-ISA fixture, guarded output buffers, seeded random
// spans and lighting, and the comparison that prints ISA, method, pixel and both values on failure.
#pragma once

#include <gtest/gtest.h>
#include <reference.hpp>
#include <spanshade/spanshade.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace spanshade::test {

inline constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse41, Isa::avx2, Isa::avx512, Isa::neon};
inline constexpr Method kAllMethods[] = {Method::exact_naive, Method::exact,    Method::exact_ieee,
                                         Method::gouraud,     Method::lyon,     Method::angular,
                                         Method::bisection,   Method::adaptive, Method::floor};

// Bit-for-bit equality of two float buffers (-0 != +0, NaN == the same NaN). Empty buffers are equal: memcmp
// on an empty vector's data() would pass it a null pointer.
inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0);
}

// The whole suite runs once per ISA; an ISA the CPU (or this build) lacks is skipped, never faked.
class IsaTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (!isa_supported(GetParam())) {
      GTEST_SKIP() << isa_name(GetParam())
                   << (isa_compiled(GetParam()) ? " not supported by this CPU/OS" : " not compiled into this build");
    }
  }
  Isa isa() const { return GetParam(); }
};

// Worst error/bound ratio seen per label, printed at the end of a test (what the bounds leave to spare).
class Tally {
 public:
  void add(const std::string& key, double err, double bound) {
    Entry& e = worst_[key];
    if (bound > 0.0 && err / bound > e.ratio) {
      e.ratio = err / bound;
      e.err = err;
    }
    ++e.spans;
  }
  void print(Isa isa) const {
    for (const auto& [key, e] : worst_) {
      std::printf("[ measured ] %-7s %-40s worst err/bound %.3f (|err| %.3g there) (%ld spans)\n", isa_name(isa),
                  key.c_str(), e.ratio, e.err, e.spans);
    }
  }

 private:
  struct Entry {
    double err = 0.0, ratio = 0.0;
    long spans = 0;
  };
  std::map<std::string, Entry> worst_;
};

struct IsaParamName {
  std::string operator()(const ::testing::TestParamInfo<Isa>& info) const { return isa_name(info.param); }
};

// Lighter runs (qemu, sanitizers) set SPANSHADE_TEST_QUICK=1: fewer random spans, same checks.
inline bool quick_mode() {
  const char* q = std::getenv("SPANSHADE_TEST_QUICK");
  return q != nullptr && *q != '\0' && std::strcmp(q, "0") != 0;
}
inline int scaled(int full) { return quick_mode() ? (full + 7) / 8 : full; }

inline glm::dvec3 to_d(const float* v) { return {v[0], v[1], v[2]}; }

inline glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const glm::dvec3 v{g(rng), g(rng), g(rng)};
    const double len = glm::length(v);
    if (len > 1e-6) return v / len;
  }
}

// A unit vector perpendicular to a (unit).
inline glm::dvec3 random_perpendicular(std::mt19937& rng, const glm::dvec3& a) {
  for (;;) {
    const glm::dvec3 r = random_unit(rng);
    const glm::dvec3 w = r - glm::dot(r, a) * a;
    const double len = glm::length(w);
    if (len > 1e-3) return w / len;
  }
}

// Unit ends psi apart, then scaled by the given lengths; the span runs from na (pixel 0) to nb (pixel count-1).
struct SpanCase {
  Span span;
  double psi_deg = 0.0;
  bool unit_ends = true;
};

inline SpanCase make_span(std::mt19937& rng, int count, double psi_deg, double len_a, double len_b) {
  const glm::dvec3 a = random_unit(rng);
  const glm::dvec3 w = random_perpendicular(rng, a);
  const double psi = psi_deg * M_PI / 180.0;
  const glm::dvec3 b = std::cos(psi) * a + std::sin(psi) * w;
  const float na[3] = {float(a.x * len_a), float(a.y * len_a), float(a.z * len_a)};
  const float nb[3] = {float(b.x * len_b), float(b.y * len_b), float(b.z * len_b)};
  SpanCase c;
  c.span = span_between(count, na, nb);
  c.psi_deg = psi_deg;
  c.unit_ends = len_a == 1.0 && len_b == 1.0;
  return c;
}

// Random spans that cover what a rasterizer hands over: lengths 0-2048 (a third of them short), psi 0-179 deg (half of
// them below 45 deg, log-uniform, where adaptive bisects), unit ends, edge-interpolated ends (lengths cos(alpha/2),
// alpha <= 60 deg) or ends of any scale with a length ratio up to 4.
inline SpanCase random_span(std::mt19937& rng, int max_count = 2048) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int count = u01(rng) < 0.33 ? int(u01(rng) * 65) : int(u01(rng) * (max_count + 1));
  const double psi = u01(rng) < 0.5 ? 179.0 * u01(rng) : std::pow(10.0, -2.0 + u01(rng) * std::log10(4500.0));
  const double kind = u01(rng);
  double la = 1.0, lb = 1.0;
  if (kind > 0.4 && kind <= 0.8) {
    la = std::cos(0.5 * u01(rng) * M_PI / 3.0);
    lb = std::cos(0.5 * u01(rng) * M_PI / 3.0);
  } else if (kind > 0.8) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * u01(rng));
    la = scale;
    lb = scale * std::pow(4.0, 2.0 * u01(rng) - 1.0);
  }
  return make_span(rng, count, psi, la, lb);
}

// A material whose terms sum to at most 1 (so no clamp hides an error) and 1-2 directional lights.
// The light and half vector are drawn near the span's normals so both terms, and the terminator, occur.
inline ShadingSetup random_setup(std::mt19937& rng, const Span& span, double exponent, Method method, Isa isa) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ShadingSetup s;
  s.method = method;
  s.isa = isa;
  s.light_count = u01(rng) < 0.75 ? 1 : 2;
  s.material.ambient = float(0.1 * u01(rng));
  const double rest = 1.0 - s.material.ambient;
  if (exponent < 0.0) {
    s.material.diffuse = float(rest / s.light_count);
    s.material.specular = 0.0f;
  } else {
    s.material.diffuse = float(0.5 * rest / s.light_count);
    s.material.specular = float(0.5 * rest / s.light_count);
    s.material.exponent = float(exponent);
  }
  for (float& c : s.material.colour) c = float(0.5 + 0.5 * u01(rng));
  // One colour for every term: rgba = round(255 clamp(I c, 0, 1)), which outputs_sane() checks (the colour
  // model's passes have their own tests, test_colour_model.cpp).
  for (int c = 0; c < 3; ++c) s.material.specular_colour[c] = s.material.colour[c];
  const glm::dvec3 mid = to_d(span.n0) + 0.5 * double(span.count > 0 ? span.count - 1 : 0) * to_d(span.dn);
  const glm::dvec3 centre = glm::length(mid) > 0.0 ? glm::normalize(mid) : glm::dvec3(0, 0, 1);
  s.viewer.kind = ViewerKind::half_vector;
  for (int l = 0; l < s.light_count; ++l) {
    const glm::dvec3 L = glm::normalize(centre + 1.2 * random_unit(rng));
    const glm::dvec3 H = glm::normalize(centre + 0.4 * random_unit(rng));
    for (int k = 0; k < 3; ++k) {
      s.lights[l].direction[k] = float(L[k]);
      s.half_vectors[l][k] = float(H[k]);
    }
  }
  return s;
}

inline Shader must_prepare(const ShadingSetup& setup) {
  Shader shader;
  const Status st = prepare(setup, &shader);
  EXPECT_EQ(st, Status::ok) << status_message(st) << " (method " << method_name(setup.method) << ", isa "
                            << isa_name(setup.isa) << ")";
  return shader;
}

// Output buffers with canaries before and after, and a start offset 0..15 so alignment varies.
class Guarded {
 public:
  static constexpr int kGuard = 32;
  static constexpr std::uint32_t kCanary = 0xDEADBEEFu;
  Guarded(int count, int offset)
      : count_(count), offset_(offset), f_(std::size_t(count + 2 * kGuard + 16)), u_(f_.size(), kCanary) {
    const float canary = canary_float();
    for (float& x : f_) x = canary;
  }
  float* intensity() { return f_.data() + kGuard + offset_; }
  std::uint32_t* rgba() { return u_.data() + kGuard + offset_; }
  const float* intensity() const { return f_.data() + kGuard + offset_; }
  const std::uint32_t* rgba() const { return u_.data() + kGuard + offset_; }
  // False (and where) if a canary outside [0, count) of either buffer was overwritten.
  bool intact(std::string* where) const {
    const float canary = canary_float();
    for (std::size_t k = 0; k < f_.size(); ++k) {
      const long rel = long(k) - kGuard - offset_;
      if (rel >= 0 && rel < count_) continue;
      if (std::memcmp(&f_[k], &canary, sizeof canary) != 0 || u_[k] != kCanary) {
        *where = "pixel " + std::to_string(rel) + " of a " + std::to_string(count_) + "-pixel span (offset " +
                 std::to_string(offset_) + ")";
        return false;
      }
    }
    return true;
  }
  // True if no pixel of the span itself was written (count 0 and error returns).
  bool untouched() const {
    const float canary = canary_float();
    for (std::size_t k = 0; k < f_.size(); ++k) {
      if (std::memcmp(&f_[k], &canary, sizeof canary) != 0 || u_[k] != kCanary) return false;
    }
    return true;
  }

 private:
  static float canary_float() {
    float c;
    std::memcpy(&c, &kCanary, sizeof c);  // a negative value (-6.3e18) no kernel produces
    return c;
  }
  int count_, offset_;
  std::vector<float> f_;
  std::vector<std::uint32_t> u_;
};

// Shades into guarded buffers (start offset `offset`) and checks status and canaries.
struct Shaded {
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgba;
};
inline Shaded shade_checked(const Shader& shader, const Span& span, int offset, const std::string& label) {
  Guarded g(span.count, offset);
  const Status st = shade_span(shader, span, g.intensity(), g.rgba());
  EXPECT_EQ(st, Status::ok) << label << ": " << status_message(st);
  std::string where;
  EXPECT_TRUE(g.intact(&where)) << label << ": wrote outside the output at " << where;
  Shaded out;
  out.intensity.assign(g.intensity(), g.intensity() + span.count);
  out.rgba.assign(g.rgba(), g.rgba() + span.count);
  return out;
}

inline std::string label_of(Isa isa, Method m, const std::string& extra = "") {
  return std::string("isa ") + isa_name(isa) + ", method " + method_name(m) + (extra.empty() ? "" : ", ") + extra;
}

// Every output pixel is finite, in [0, 1], with alpha 255 and channels that round 255 * colour * intensity (a
// setup with one colour for every term and white lights).
inline ::testing::AssertionResult outputs_sane(const Shaded& out, const ShadingSetup& setup) {
  for (std::size_t i = 0; i < out.intensity.size(); ++i) {
    const float v = out.intensity[i];
    if (!(v >= 0.0f && v <= 1.0f)) {
      return ::testing::AssertionFailure() << "pixel " << i << ": intensity " << v << " outside [0, 1]";
    }
    const std::uint32_t px = out.rgba[i];
    if ((px >> 24) != 255u) return ::testing::AssertionFailure() << "pixel " << i << ": alpha " << (px >> 24);
    for (int c = 0; c < 3; ++c) {
      // round(255 clamp(I c, 0, 1)) for the unclamped I: v = min(I, 1) gives it exactly where v < 1; where v = 1,
      // I >= 1 and the channel is at least 255 c (a highlight on a coloured material whitens).
      const double want = 255.0 * double(setup.material.colour[c]) * double(v);
      const double got = double((px >> (8 * c)) & 0xFFu);
      // float rounding of v * (255 c) before it is rounded to an integer (rgba_of): a few ulps of 255 (one is 3e-5).
      constexpr double kChannelRounding = 1e-4;
      if (v == 1.0f ? got < want - 0.5 - kChannelRounding : std::fabs(got - want) > 0.5 + kChannelRounding) {
        return ::testing::AssertionFailure()
               << "pixel " << i << " channel " << c << ": " << got << " for 255*c*I = " << want;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace spanshade::test
