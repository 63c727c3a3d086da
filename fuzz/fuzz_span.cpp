// libFuzzer harness for the span API: the bytes become a ShadingSetup (any floats, including NaN, Inf,
// denormals and out-of-range values; any method, light and viewer kind; only ISAs this CPU supports) and
// a few spans. prepare() must either refuse the setup or accept only what spanshade.h allows; a prepared
// shader must then, for every span:
//   - write exactly `count` entries (canaries on both sides; ASan catches reads),
//   - give intensities in [0, 1], never NaN, and rgba = round(255 * clamp(I * colour)) +-1 with alpha 255,
//   - give the same bits through shade_spans() as through shade_span(),
//   - for exact-ieee, give the same bits on every supported ISA; for every other method, rgba within 1 code on
//     every supported ISA (adaptive: within 2 tolerance + 1, each ISA being within the tolerance of Phong),
//   - under FTZ+DAZ (prepare() and the kernels), the same result: rgba within 1 code, intensity within 1e-6 (+
//     2 tolerance for adaptive, whose tier choice may flip at a bound's edge),
//   - at any conditioning and exponent: stay within spanshade.h's bound of float64 Phong (exact family
//     (Sum kd + n Sum ks) 4e-5 + 1e-6; adaptive the tolerance plus that).
// Any violation aborts with a message naming the check. Build: scripts/fuzz.sh (clang, -DSPANSHADE_FUZZ=ON).
#include <fuzzer/FuzzedDataProvider.h>
#include <spanshade/spanshade.h>
#include <xmmintrin.h>
#include <shader_state.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "reference.hpp"

namespace {

using spanshade::Isa;
using spanshade::Method;

constexpr int kMaxFuzzPixels = 2048;  // keeps memory and time per input small
constexpr int kMaxFuzzSpans = 6;
constexpr int kCanary = 16;
constexpr std::uint32_t kCanaryBits = 0xDEADBEEFu;

// What is being checked, printed on failure with %a floats so a regression test can rebuild it exactly.
const spanshade::ShadingSetup* g_setup = nullptr;
const spanshade::Span* g_span = nullptr;

void print_vec(const char* name, const float* v) { std::fprintf(stderr, " %s {%a, %a, %a}", name, v[0], v[1], v[2]); }

void print_case() {
  if (g_setup != nullptr) {
    const spanshade::ShadingSetup& s = *g_setup;
    const spanshade::Material& m = s.material;
    std::fprintf(stderr, "setup: method %s isa %s tolerance %a ambient %a diffuse %a specular %a exponent %a",
                 spanshade::method_name(s.method), spanshade::isa_name(s.isa), s.tolerance_lsb, m.ambient, m.diffuse,
                 m.specular, m.exponent);
    print_vec("colour", m.colour);
    print_vec("specular_colour", m.specular_colour);
    print_vec("ambient_colour", m.ambient_colour);
    std::fprintf(stderr, " float_format %d\n", static_cast<int>(s.float_format));
    std::fprintf(stderr, "\n  viewer kind %d", static_cast<int>(s.viewer.kind));
    print_vec("direction", s.viewer.direction);
    print_vec("position", s.viewer.position);
    std::fprintf(stderr, "\n  light_count %d\n", s.light_count);
    for (int l = 0; l < s.light_count && l < spanshade::kMaxLights; ++l) {
      std::fprintf(stderr, "  light %d kind %d intensity %a", l, static_cast<int>(s.lights[l].kind),
                   s.lights[l].intensity);
      print_vec("direction", s.lights[l].direction);
      print_vec("half_vector", s.half_vectors[l]);
      print_vec("position", s.lights[l].position);
      print_vec("attenuation", s.lights[l].attenuation);
      print_vec("spot_axis", s.lights[l].spot_axis);
      print_vec("colour", s.lights[l].colour);
      std::fprintf(stderr, " spot_cutoff_deg %a spot_exponent %a\n", s.lights[l].spot_cutoff_deg,
                   s.lights[l].spot_exponent);
    }
  }
  if (g_span != nullptr) {
    std::fprintf(stderr, "span: count %d", g_span->count);
    print_vec("n0", g_span->n0);
    print_vec("dn", g_span->dn);
    std::fprintf(stderr, " p0 {%a, %a, %a, %a} dp {%a, %a, %a, %a}\n", g_span->p0[0], g_span->p0[1], g_span->p0[2],
                 g_span->p0[3], g_span->dp[0], g_span->dp[1], g_span->dp[2], g_span->dp[3]);
  }
}

[[noreturn]] void fail(const char* check, const char* detail) {
  std::fprintf(stderr, "fuzz_span: check failed: %s (%s)\n", check, detail);
  print_case();
  std::abort();
}

// Mostly ordinary values, often edge cases, sometimes raw bit patterns.
float fuzz_float(FuzzedDataProvider& fdp) {
  static const float kSpecial[] = {0.0f,
                                   -0.0f,
                                   1.0f,
                                   -1.0f,
                                   0.5f,
                                   1e-30f,
                                   -1e-30f,
                                   1e30f,
                                   -1e30f,
                                   std::numeric_limits<float>::denorm_min(),
                                   std::numeric_limits<float>::min(),
                                   std::numeric_limits<float>::max(),
                                   -std::numeric_limits<float>::max(),
                                   std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity(),
                                   std::numeric_limits<float>::quiet_NaN(),
                                   4096.0f,
                                   4096.5f,
                                   1e-7f,
                                   255.0f};
  switch (fdp.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: {
      const auto bits = fdp.ConsumeIntegral<std::uint32_t>();
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }
    case 1: return kSpecial[fdp.ConsumeIntegralInRange<std::size_t>(0, sizeof kSpecial / sizeof kSpecial[0] - 1)];
    default: return fdp.ConsumeFloatingPointInRange<float>(-2.0f, 2.0f);
  }
}

void fuzz_vec(FuzzedDataProvider& fdp, float* v) {
  for (int k = 0; k < 3; ++k) v[k] = fuzz_float(fdp);
}

std::vector<Isa> supported_isas() {
  std::vector<Isa> isas;
  for (int i = 0; i < spanshade::kIsaCount; ++i) {
    if (spanshade::isa_supported(static_cast<Isa>(i))) isas.push_back(static_cast<Isa>(i));
  }
  return isas;
}

spanshade::ShadingSetup fuzz_setup(FuzzedDataProvider& fdp, const std::vector<Isa>& isas) {
  spanshade::ShadingSetup s;
  // Values one past the valid range too, so the refusals are exercised.
  s.method = static_cast<Method>(fdp.ConsumeIntegralInRange<int>(0, spanshade::kMethodCount));
  const int isa_pick = fdp.ConsumeIntegralInRange<int>(0, static_cast<int>(isas.size()));
  s.isa = isa_pick == static_cast<int>(isas.size()) ? Isa::best : isas[static_cast<std::size_t>(isa_pick)];
  const bool plain = fdp.ConsumeBool();  // half the inputs keep sane materials to reach the kernels more often
  s.material.ambient = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 0.5f) : fuzz_float(fdp);
  s.material.diffuse = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 1.0f) : fuzz_float(fdp);
  s.material.specular = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 1.0f) : fuzz_float(fdp);
  s.material.exponent = plain ? static_cast<float>(fdp.ConsumeIntegralInRange<int>(0, 128)) : fuzz_float(fdp);
  for (float& c : s.material.colour) c = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 1.0f) : fuzz_float(fdp);
  s.light_count = fdp.ConsumeIntegralInRange<int>(0, spanshade::kMaxLights + 1);
  for (spanshade::Light& l : s.lights) {
    l.kind = static_cast<spanshade::LightKind>(fdp.ConsumeIntegralInRange<int>(0, 2));
    if (fdp.ConsumeBool()) l.kind = spanshade::LightKind::directional;
    fuzz_vec(fdp, l.direction);
    l.intensity = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 1.0f) : fuzz_float(fdp);
  }
  s.viewer.kind = static_cast<spanshade::ViewerKind>(fdp.ConsumeIntegralInRange<int>(0, 3));
  if (fdp.ConsumeBool()) s.viewer.kind = spanshade::ViewerKind::infinite;
  fuzz_vec(fdp, s.viewer.direction);
  for (auto& h : s.half_vectors) fuzz_vec(fdp, h);
  s.tolerance_lsb = plain ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 8.0f) : fuzz_float(fdp);
  // The colour model (last, so the corpus still decodes the fields above as before): one colour for every term
  // and white lights (one kernel call, rgba = I c), plain colours (the passes), or hostile ones; now and then a
  // float format one past the range.
  const int colours = fdp.ConsumeIntegralInRange<int>(0, 2);
  const auto colour = [&](float* rgb) {
    for (int c = 0; c < 3; ++c) {
      rgb[c] = colours == 1 ? fdp.ConsumeFloatingPointInRange<float>(0.0f, 1.0f) : fuzz_float(fdp);
    }
  };
  if (colours == 0) {
    for (int c = 0; c < 3; ++c) s.material.specular_colour[c] = s.material.colour[c];
  } else {
    colour(s.material.specular_colour);
    if (fdp.ConsumeBool()) colour(s.material.ambient_colour);
    for (spanshade::Light& l : s.lights) colour(l.colour);
  }
  if (fdp.ConsumeIntegralInRange<int>(0, 15) == 0) s.float_format = static_cast<spanshade::FloatFormat>(2);
  return s;
}

// ambient_colour all three negative: the ambient term takes the diffuse colour (spanshade.h).
bool ambient_follows_diffuse(const spanshade::Material& m) {
  return m.ambient_colour[0] < 0.0f && m.ambient_colour[1] < 0.0f && m.ambient_colour[2] < 0.0f;
}

// One colour for every term and white lights: rgba = round(255 clamp(I c, 0, 1)) of the intensity output's I.
bool one_colour(const spanshade::ShadingSetup& s) {
  const spanshade::Material& m = s.material;
  for (int c = 0; c < 3; ++c) {
    if (m.specular_colour[c] != m.colour[c] || !ambient_follows_diffuse(m)) return false;
    for (int l = 0; l < s.light_count; ++l) {
      if (s.lights[l].colour[c] != 1.0f) return false;
    }
  }
  return true;
}

// spanshade.h: prepare() flushes inputs below 2^-126 to 0 on their bits, so a negative denormal is an accepted 0.
bool finite_nonneg(float x) {
  return std::isfinite(x) && (x >= 0.0f || std::fabs(x) < std::numeric_limits<float>::min());
}

// prepare() said ok: the setup must be one spanshade.h allows.
void check_accepted(const spanshade::ShadingSetup& s) {
  const spanshade::Material& m = s.material;
  if (!finite_nonneg(m.ambient) || !finite_nonneg(m.diffuse) || !finite_nonneg(m.specular))
    fail("accepted", "coefficient");
  if (!finite_nonneg(m.exponent) || m.exponent > spanshade::kMaxExponent) fail("accepted", "exponent");
  if (!finite_nonneg(s.tolerance_lsb)) fail("accepted", "tolerance");
  const auto colour_ok = [](const float* rgb) {
    for (int c = 0; c < 3; ++c) {
      if (!finite_nonneg(rgb[c]) || rgb[c] > 1.0f) return false;
    }
    return true;
  };
  if (!colour_ok(m.colour) || !colour_ok(m.specular_colour)) fail("accepted", "colour");
  if (!ambient_follows_diffuse(m) && !colour_ok(m.ambient_colour)) fail("accepted", "ambient colour");
  for (int l = 0; l < s.light_count; ++l) {
    if (!colour_ok(s.lights[l].colour)) fail("accepted", "light colour");
  }
  if (static_cast<int>(s.float_format) >= spanshade::kFloatFormatCount) fail("accepted", "float format");
  if (s.light_count < 1 || s.light_count > spanshade::kMaxLights) fail("accepted", "light_count");
  if (static_cast<int>(s.method) >= spanshade::kMethodCount) fail("accepted", "method");
}

struct Buffers {
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgba;
  explicit Buffers(int count) : intensity(count + 2 * kCanary), rgba(count + 2 * kCanary, kCanaryBits) {
    float canary;
    std::memcpy(&canary, &kCanaryBits, sizeof canary);
    intensity.assign(intensity.size(), canary);
  }
  float* i_out() { return intensity.data() + kCanary; }
  std::uint32_t* rgba_out() { return rgba.data() + kCanary; }
  bool same_bits(const Buffers& o) const {
    return intensity.size() == o.intensity.size() &&
           std::memcmp(intensity.data(), o.intensity.data(), intensity.size() * sizeof(float)) == 0 &&
           std::memcmp(rgba.data(), o.rgba.data(), rgba.size() * sizeof(std::uint32_t)) == 0;
  }
  // Only entries [0, i_count) of intensity and [0, rgba_count) of rgba may have been written.
  void check_canaries(int i_count, int rgba_count) const {
    auto inside = [](std::size_t k, int n) { return k >= kCanary && k < kCanary + static_cast<std::size_t>(n); };
    for (std::size_t k = 0; k < rgba.size(); ++k) {
      std::uint32_t bits;
      std::memcpy(&bits, &intensity[k], sizeof bits);
      if (!inside(k, i_count) && bits != kCanaryBits) fail("canary", "an intensity write outside [0, count)");
      if (!inside(k, rgba_count) && rgba[k] != kCanaryBits) fail("canary", "an rgba write outside [0, count)");
    }
  }
};

void check_pixels(const spanshade::ShadingSetup& s, const float* intensity, const std::uint32_t* rgba, int count) {
  for (int i = 0; i < count; ++i) {
    const float v = intensity[i];
    if (!(v >= 0.0f && v <= 1.0f)) fail("intensity in [0, 1]", std::isnan(v) ? "NaN" : "out of range");
    if ((rgba[i] >> 24) != 0xFFu) fail("rgba", "alpha is not 255");
    if (!one_colour(s)) continue;  // the channels are checked against float64 per channel (check_accuracy)
    for (int c = 0; c < 3; ++c) {
      // round(255 clamp(I c, 0, 1)) of the unclamped I: exactly known from v = min(I, 1) where v < 1; at v = 1
      // (I >= 1) the channel is at least that of I = 1.
      const int got = static_cast<int>((rgba[i] >> (8 * c)) & 0xFFu);
      const int want = spanshade::reference::to_lsb(v, s.material.colour[c]);
      if (v < 1.0f ? std::abs(got - want) > 1 : got < want - 1) {
        fail("rgba", "channel differs from round(255 * clamp(I * colour, 0, 1)) by more than 1");
      }
    }
  }
}

void check_accuracy(const spanshade::ShadingSetup& s, const spanshade::Shader& shader, const spanshade::Span& span,
                    const float* intensity, const std::uint32_t* rgba) {
  const bool exact_family =
      s.method == Method::exact || s.method == Method::exact_ieee || s.method == Method::exact_naive;
  if (!(exact_family || s.method == Method::adaptive)) return;
  // spanshade.h's bound, at any conditioning: (Sum kd + n Sum ks) 4e-5 + 1e-6 (prepare()'s own kd, ks).
  double kd = 0.0, ks = 0.0;
  const spanshade::detail::Prepared& prepared = spanshade::detail::state_of(shader).prepared;
  for (int l = 0; l < prepared.light_count; ++l) {
    kd += prepared.lights[l].kd;
    ks += prepared.specular ? prepared.lights[l].ks : 0.0;
  }
  const double n = prepared.specular ? prepared.exponent : 0.0;
  const double bound = (kd + n * ks) * 4e-5 + 1e-6 + (s.method == Method::adaptive ? s.tolerance_lsb / 255.0 : 0.0);
  // The kernels are judged with prepare()'s unit vectors: when L is nearly -V the half vector is ill-conditioned
  // and prepare() (float sum) and the reference (double sum) legitimately pick different ones.
  const auto with_prepared_vectors = [&](spanshade::reference::Lighting lit) {
    // prepare()'s exponent too: a denormal one is 0 there (spanshade.h), where max(N.H, 0)^0 = 1 lights every
    // pixel.
    if (prepared.specular) lit.exponent = prepared.exponent;
    for (int l = 0; l < lit.light_count; ++l) {
      const spanshade::detail::PreparedLight& pl = prepared.lights[l];
      lit.l[l] = glm::dvec3(pl.l[0], pl.l[1], pl.l[2]);
      lit.h[l] = glm::dvec3(pl.h[0], pl.h[1], pl.h[2]);
    }
    // Positional scenes form H per pixel from L and the view direction: prepare()'s unit view too (a denormal
    // component that prepare() flushes decides H where L is -V).
    if (lit.positional && !lit.local_viewer)
      lit.view = glm::dvec3(prepared.view[0], prepared.view[1], prepared.view[2]);
    return lit;
  };
  const spanshade::reference::Lighting lit = with_prepared_vectors(spanshade::reference::lighting_from(s));
  // A directional light opposite the infinite viewer (L + V shorter than 1e-3) in a positional scene: the kernels
  // form H per pixel from float L and V, whose sum has no direction left to round (spanshade.h: that light's
  // specular term is not bounded there). Directional scenes take prepare()'s H, computed once in double.
  if (lit.positional && !lit.local_viewer && prepared.specular) {
    for (int l = 0; l < lit.light_count; ++l) {
      const glm::dvec3 sum = lit.l[l] + lit.view;
      const double sum2 = sum.x * sum.x + sum.y * sum.y + sum.z * sum.z;
      if (lit.kind[l] == spanshade::LightKind::directional && sum2 < 1e-6) return;
    }
  }
  for (int i = 0; i < span.count; ++i) {
    const double ref = spanshade::reference::phong_pixel(lit, span, i);
    if (std::abs(intensity[i] - ref) > bound) {
      char detail[200];
      std::snprintf(detail, sizeof detail, "%s pixel %d of %d: %.9g vs float64 %.9g (bound %.3g)",
                    spanshade::method_name(s.method), i, span.count, intensity[i], ref, bound);
      fail("accuracy", detail);
    }
  }
  // Each rgba channel against float64's I_c (spanshade.h's colour model): within half an LSB and the bound.
  for (int c = 0; c < 3; ++c) {
    const spanshade::reference::Lighting lit_c = with_prepared_vectors(spanshade::reference::channel_lighting(s, c));
    for (int i = 0; i < span.count; ++i) {
      const double want = 255.0 * std::clamp(spanshade::reference::phong_pixel_unclamped(lit_c, span, i), 0.0, 1.0);
      const int got = static_cast<int>((rgba[i] >> (8 * c)) & 0xFFu);
      if (std::abs(got - want) > 0.5 + 255.0 * bound + 1e-3) {
        char detail[200];
        std::snprintf(detail, sizeof detail, "%s pixel %d channel %d: %d vs float64 %.6g (bound %.3g LSB)",
                      spanshade::method_name(s.method), i, c, got, want, 0.5 + 255.0 * bound);
        fail("rgba accuracy", detail);
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<Isa> isas = supported_isas();
  FuzzedDataProvider fdp(data, size);
  const spanshade::ShadingSetup setup = fuzz_setup(fdp, isas);
  g_setup = &setup;
  g_span = nullptr;
  spanshade::Shader shader;
  const spanshade::Status status = spanshade::prepare(setup, &shader);
  if (spanshade::status_message(status) == nullptr) fail("status_message", "null");
  if (status != spanshade::Status::ok) {
    float out = 0.0f;
    if (spanshade::shade_span(shader, spanshade::Span{}, &out, nullptr) != spanshade::Status::bad_shader) {
      fail("refused shader", "a shader prepare() refused still shades");
    }
    return 0;
  }
  check_accepted(setup);

  const int span_count = fdp.ConsumeIntegralInRange<int>(1, kMaxFuzzSpans);
  std::vector<spanshade::Span> spans(static_cast<std::size_t>(span_count));
  std::vector<Buffers> outs;
  std::vector<spanshade::SpanJob> jobs;
  for (spanshade::Span& span : spans) {
    // Mostly valid counts; sometimes negative or beyond kMaxSpanPixels (nothing may be written then).
    const int pick = fdp.ConsumeIntegralInRange<int>(0, 15);
    span.count = pick == 0   ? -fdp.ConsumeIntegralInRange<int>(1, 3)
                 : pick == 1 ? spanshade::kMaxSpanPixels + 1
                 : pick < 8  ? fdp.ConsumeIntegralInRange<int>(0, 40)
                             : fdp.ConsumeIntegralInRange<int>(0, kMaxFuzzPixels);
    fuzz_vec(fdp, span.n0);
    if (fdp.ConsumeBool()) {
      fuzz_vec(fdp, span.dn);
    } else {  // small steps, as a rasterizer makes them
      for (float& d : span.dn) d = fdp.ConsumeFloatingPointInRange<float>(-0.05f, 0.05f);
    }
    g_span = &span;
    const bool valid = span.count >= 0 && span.count <= spanshade::kMaxSpanPixels;
    const int n = valid ? span.count : 0;
    outs.emplace_back(n);
    Buffers& b = outs.back();
    const bool want_i = fdp.ConsumeIntegralInRange<int>(0, 7) != 0,
               want_rgba = fdp.ConsumeIntegralInRange<int>(0, 7) != 0;
    const spanshade::Status s =
        spanshade::shade_span(shader, span, want_i ? b.i_out() : nullptr, want_rgba ? b.rgba_out() : nullptr);
    if (s != (valid ? spanshade::Status::ok : spanshade::Status::bad_count))
      fail("shade_span status", spanshade::status_message(s));
    b.check_canaries(want_i ? n : 0, want_rgba ? n : 0);
    if (!valid || !want_i || !want_rgba) {
      span.count = n;  // shade again with both outputs for the remaining checks
      Buffers full(n);
      if (spanshade::shade_span(shader, span, full.i_out(), full.rgba_out()) != spanshade::Status::ok)
        fail("shade_span", "retry");
      b = full;
    }
    check_pixels(setup, b.i_out(), b.rgba_out(), n);
    check_accuracy(setup, shader, span, b.i_out(), b.rgba_out());
    jobs.push_back(spanshade::SpanJob{span, nullptr, nullptr});
  }

  g_span = nullptr;
  // shade_spans(): the same bits as the single calls.
  std::vector<Buffers> batch;
  for (const spanshade::SpanJob& j : jobs) batch.emplace_back(j.span.count);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].intensity = batch[k].i_out();
    jobs[k].rgba = batch[k].rgba_out();
  }
  if (spanshade::shade_spans(shader, jobs.data(), static_cast<std::int32_t>(jobs.size())) != spanshade::Status::ok) {
    fail("shade_spans", "status");
  }
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    batch[k].check_canaries(jobs[k].span.count, jobs[k].span.count);
    if (!batch[k].same_bits(outs[k])) fail("shade_spans", "differs from shade_span");
  }

  // Every supported ISA, and FTZ+DAZ: exact-ieee the same bits across ISAs; every method's rgba within 1 code
  // (adaptive: within 2 tolerance + 1) across ISAs and with FTZ+DAZ.
  // (Any tolerance above 128 LSB allows every code: capped before the conversion to int.)
  const int codes = setup.method == Method::adaptive
                        ? 1 + static_cast<int>(std::ceil(std::fmin(2.0 * setup.tolerance_lsb, 256.0)))
                        : 1;
  const double slack = 1e-6 + (setup.method == Method::adaptive ? 2.0 * setup.tolerance_lsb / 255.0 : 0.0);
  for (Isa isa : isas) {
    for (const bool ftz : {false, true}) {
      if (!ftz && isa == spanshade::shader_isa(shader)) continue;
      spanshade::ShadingSetup other = setup;
      other.isa = isa;
      const unsigned saved = _mm_getcsr();
      if (ftz) _mm_setcsr(saved | 0x8040u);
      spanshade::Shader other_shader;
      const spanshade::Status st = spanshade::prepare(other, &other_shader);
      std::vector<Buffers> other_outs;
      for (std::size_t k = 0; k < spans.size() && st == spanshade::Status::ok; ++k) {
        other_outs.emplace_back(spans[k].count);
        spanshade::shade_span(other_shader, spans[k], other_outs.back().i_out(), other_outs.back().rgba_out());
      }
      _mm_setcsr(saved);
      if (st != spanshade::Status::ok) fail("prepare on another ISA or under FTZ/DAZ", spanshade::status_message(st));
      for (std::size_t k = 0; k < spans.size(); ++k) {
        g_span = &spans[k];
        char detail[160];
        std::snprintf(detail, sizeof detail, "%s%s against %s", spanshade::isa_name(isa), ftz ? " with FTZ/DAZ" : "",
                      spanshade::isa_name(spanshade::shader_isa(shader)));
        const Buffers& a = outs[k];
        const Buffers& b = other_outs[k];
        if (setup.method == Method::exact_ieee && !ftz && !b.same_bits(a))
          fail("exact-ieee bit-identical across ISAs", detail);
        for (int i = 0; i < spans[k].count; ++i) {
          const std::size_t at = static_cast<std::size_t>(kCanary + i);
          for (int c = 0; c < 3; ++c) {
            const int ca = static_cast<int>((a.rgba[at] >> (8 * c)) & 0xFFu),
                      cb = static_cast<int>((b.rgba[at] >> (8 * c)) & 0xFFu);
            if (std::abs(ca - cb) > codes) fail(ftz ? "FTZ/DAZ changes rgba" : "rgba across ISAs", detail);
          }
          if (ftz && isa == spanshade::shader_isa(shader) && !(std::abs(a.intensity[at] - b.intensity[at]) <= slack)) {
            fail("FTZ/DAZ changes the intensity", detail);
          }
        }
      }
    }
  }
  return 0;
}
