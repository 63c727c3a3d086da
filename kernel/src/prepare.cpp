// prepare(): validate the shading setup once per draw call and derive everything the kernels need,
// so that no parameter is checked per span or per pixel. Also the per-span entry point.
#include <cmath>

#include "dispatch.hpp"

namespace spanshade {
namespace {

constexpr std::uint32_t kShaderMagic = 0x5350534Eu;  // "SPSN": set only by a successful prepare()

bool finite_nonneg(float x) noexcept { return std::isfinite(x) && x >= 0.0f; }

// Unit vector in double; false for zero, NaN or Inf.
bool unit3(const float* v, double* out) noexcept {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  const double len = std::sqrt(double{v[0]} * v[0] + double{v[1]} * v[1] + double{v[2]} * v[2]);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  for (int k = 0; k < 3; ++k) out[k] = v[k] / len;
  return true;
}

// Largest slope of cos^n over the angle: M_n = sqrt(n) ((n-1)/n)^((n-1)/2) (docs/MATH.md §3.4); infinite for 0 < n < 1.
double specular_slope(double n) noexcept {
  if (n == 0.0) return 0.0;
  if (n < 1.0) return INFINITY;
  return std::sqrt(n) * std::pow((n - 1.0) / n, 0.5 * (n - 1.0));
}

// The largest residual d with kd d + ks (1 - (1-d)^n) <= budget (docs/MATH.md §4.3), by bisection.
double residual_budget(double kd, double ks, double n, double budget) noexcept {
  auto error = [&](double d) { return kd * d + ks * (n > 0.0 ? -std::expm1(n * std::log1p(-d)) : 0.0); };
  if (error(1.0) <= budget) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (error(mid) <= budget ? lo : hi) = mid;
  }
  return lo;
}

// The adaptive method's budget split: half for the bisection residual d, half for the direction gap
// between its arc and standard Phong. 2 % is kept back for float32 rounding.
void prepare_adaptive(const ShadingSetup& setup, detail::Prepared& p) noexcept {
  p.d_max = 0.0f;
  p.gap_max = 0.0f;
  p.budget = 0.0f;
  for (float& e : p.stop_e0) e = -1.0f;  // never stop: exact
  const double budget = 0.98 * setup.tolerance_lsb / 255.0;
  if (setup.method != Method::adaptive || !(budget > 0.0)) return;
  p.budget = static_cast<float>(budget);
  double kd = 0.0, ks = 0.0;
  for (int l = 0; l < p.light_count; ++l) {
    kd += p.lights[l].kd;
    ks += p.specular ? p.lights[l].ks : 0.0;
  }
  const double n = p.specular ? p.exponent : 0.0;
  const double d_max = residual_budget(kd, ks, n, 0.5 * budget);
  p.d_max = static_cast<float>(d_max);
  // Stopping at level j costs d_(j+1) = 1 - cos(psi / 2^(j+1)) <= d_max  <=>  psi <= 2^(j+1) acos(1 - d_max),
  // i.e. 1 - cos psi <= 1 - cos(min(pi, 2^(j+1) acos(1 - d_max))) = 2 sin^2(.../2).
  const double chi = std::acos(1.0 - d_max);
  for (int j = 0; j < 16; ++j) {
    const double psi = std::fmin(M_PI, std::ldexp(chi, j + 1));
    const double half = std::sin(0.5 * psi);
    // Round down so float comparisons never admit a span the double bound rejects.
    p.stop_e0[j] = std::nextafter(static_cast<float>(2.0 * half * half), 0.0f);
  }
  const double gain = kd + (ks > 0.0 ? ks * specular_slope(n) : 0.0);
  p.gap_max = gain > 0.0 && std::isfinite(gain) ? static_cast<float>(0.5 * budget / gain) : 0.0f;
  if (gain == 0.0) p.gap_max = 1.0f;  // nothing lit: any arc is exact
}

Status resolve_isa(Isa requested, Isa* out) noexcept {
  if (requested == Isa::best) {
    if (default_isa_status() != Status::ok) return default_isa_status();
    *out = default_isa();
    return Status::ok;
  }
  if (static_cast<unsigned>(requested) >= static_cast<unsigned>(kIsaCount)) return Status::bad_isa;
  if (!isa_compiled(requested)) return Status::isa_not_compiled;
  if (!isa_supported(requested)) return Status::isa_not_supported;
  *out = requested;
  return Status::ok;
}

}  // namespace

Status prepare(const ShadingSetup& setup, Shader* out) noexcept {
  if (out == nullptr) return Status::null_argument;
  *out = Shader{};
  if (static_cast<unsigned>(setup.method) >= static_cast<unsigned>(kMethodCount)) return Status::bad_method;
  Isa isa = Isa::scalar;
  if (const Status s = resolve_isa(setup.isa, &isa); s != Status::ok) return s;
  if (static_cast<int>(setup.format) >= kPixelFormatCount) return Status::bad_format;
  const Material& mat = setup.material;
  if (!std::isfinite(setup.tolerance_lsb) || setup.tolerance_lsb < 0.0f) return Status::bad_tolerance;
  // 0 < n < 1: cos^n has an infinite slope at N.H = 0, so no float32 kernel can bound its error there.
  const bool fractional_below_one = mat.exponent > 0.0f && mat.exponent < 1.0f;
  if (!std::isfinite(mat.exponent) || mat.exponent < 0.0f || mat.exponent > kMaxExponent || fractional_below_one) {
    return Status::bad_exponent;
  }
  if (!finite_nonneg(mat.ambient) || !finite_nonneg(mat.diffuse) || !finite_nonneg(mat.specular)) {
    return Status::bad_coefficient;
  }
  for (float c : mat.colour) {
    if (!finite_nonneg(c) || c > 1.0f) return Status::bad_coefficient;
  }
  if (setup.light_count < 1 || setup.light_count > kMaxLights) return Status::bad_light_count;
  if (setup.viewer.kind == ViewerKind::local) return Status::unsupported_viewer;
  if (setup.viewer.kind != ViewerKind::infinite && setup.viewer.kind != ViewerKind::half_vector) {
    return Status::unsupported_viewer;
  }
  double view[3] = {0, 0, 1};
  if (setup.viewer.kind == ViewerKind::infinite && !unit3(setup.viewer.direction, view)) {
    return Status::bad_light_direction;
  }

  detail::Prepared& p = out->prepared;
  p.light_count = setup.light_count;
  p.specular = false;
  for (int l = 0; l < setup.light_count; ++l) {
    const Light& light = setup.lights[l];
    if (light.kind == LightKind::point) return Status::unsupported_light;
    if (light.kind != LightKind::directional) return Status::unsupported_light;
    if (!finite_nonneg(light.intensity)) return Status::bad_coefficient;
    double L[3], H[3];
    if (!unit3(light.direction, L)) return Status::bad_light_direction;
    if (setup.viewer.kind == ViewerKind::half_vector) {
      if (!unit3(setup.half_vectors[l], H)) return Status::bad_light_direction;
    } else {
      // H = normalize(L + V) in double: rounding the sum to float first loses H when L is nearly -V.
      // L = -V: no half vector exists and the highlight can never face the viewer; leave H = 0.
      const double sum[3] = {L[0] + view[0], L[1] + view[1], L[2] + view[2]};
      const double len = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
      for (int k = 0; k < 3; ++k) H[k] = len > 1e-300 ? sum[k] / len : 0.0;
    }
    detail::PreparedLight& pl = p.lights[l];
    for (int k = 0; k < 3; ++k) {
      pl.l[k] = static_cast<float>(L[k]);
      pl.h[k] = static_cast<float>(H[k]);
    }
    pl.kd = mat.diffuse * light.intensity;
    pl.ks = mat.specular * light.intensity;
    if (!std::isfinite(pl.kd) || !std::isfinite(pl.ks)) return Status::bad_coefficient;
    if (pl.ks > 0.0f) p.specular = true;
  }
  for (int l = setup.light_count; l < kMaxLights; ++l) p.lights[l] = detail::PreparedLight{};
  p.ambient = mat.ambient;
  // The kernels pack colour[c] into bits 8c; BGRA is RGBA with the R and B colours swapped, nothing else.
  const bool bgra = setup.format == PixelFormat::bgra8;
  for (int k = 0; k < 3; ++k) p.colour[k] = mat.colour[bgra ? 2 - k : k];
  p.exponent = mat.exponent;
  const bool integral = std::floor(mat.exponent) == mat.exponent;
  p.int_exponent = integral ? static_cast<std::int32_t>(mat.exponent) : -1;
  p.tolerance_lsb = setup.tolerance_lsb;
  p.method = setup.method;
  p.isa = isa;
  prepare_adaptive(setup, p);

  const detail::Variant material = !p.specular ? detail::Variant::diffuse
                                   : integral  ? detail::Variant::specular_int
                                               : detail::Variant::specular_general;
  const detail::Variant variant = static_cast<detail::Variant>(
      static_cast<int>(material) + (p.light_count == 1 ? detail::kOneLightVariants : 0));
  const detail::KernelTable* table = detail::table_for(isa);
  out->fn = table->fns[static_cast<int>(setup.method)][static_cast<int>(variant)];
  out->triangle_fn = table->triangle_fns[static_cast<int>(setup.method)][static_cast<int>(variant)];
  out->magic = kShaderMagic;
  return Status::ok;
}

Span span_between(std::int32_t count, const float na[3], const float nb[3]) noexcept {
  Span s;
  s.count = count;
  const float inv = count > 1 ? 1.0f / static_cast<float>(count - 1) : 0.0f;
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = na[k];
    s.dn[k] = (nb[k] - na[k]) * inv;
  }
  return s;
}

Status shade_span(const Shader& shader, const Span& span, float* intensity, std::uint32_t* rgba) noexcept {
  if (shader.magic != kShaderMagic || shader.fn == nullptr) return Status::bad_shader;
  if (span.count < 0 || span.count > kMaxSpanPixels) return Status::bad_count;
  if (span.count == 0) return Status::ok;
  const SpanJob job{span, intensity, rgba};
  shader.fn(shader.prepared, &job, 1);
  return Status::ok;
}

Status shade_spans(const Shader& shader, const SpanJob* jobs, std::int32_t n) noexcept {
  if (shader.magic != kShaderMagic || shader.fn == nullptr) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (jobs == nullptr) return Status::null_argument;
  // Validate first, then shade the valid prefix in one call, so the kernels see only valid counts.
  std::int32_t valid = 0;
  while (valid < n && jobs[valid].span.count >= 0 && jobs[valid].span.count <= kMaxSpanPixels) ++valid;
  shader.fn(shader.prepared, jobs, valid);
  return valid == n ? Status::ok : Status::bad_count;
}

Status shade_triangle(const Shader& shader, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  if (shader.magic != kShaderMagic || shader.triangle_fn == nullptr) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (spans == nullptr) return Status::null_argument;
  // Every count first: the triangle's setup is shared by its spans, so a bad one shades none of them.
  for (std::int32_t k = 0; k < n; ++k) {
    if (spans[k].count < 0 || spans[k].count > kMaxSpanPixels) return Status::bad_count;
  }
  shader.triangle_fn(shader.prepared, tri, spans, n);
  return Status::ok;
}

}  // namespace spanshade
