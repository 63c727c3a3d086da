// prepare(): validate the shading setup once per draw call and derive everything the kernels need,
// so that no parameter is checked per span or per pixel. Also the per-span entry point.
#include <cmath>
#include <cstring>

#include "dispatch.hpp"

namespace spanshade {
namespace {

double normal_or_zero(float x) noexcept;
bool finite_nonneg(float x) noexcept { return std::isfinite(x) && normal_or_zero(x) >= 0.0; }

// Values below the normal float range count as 0: they cannot change an 8-bit output, and flushing them here
// (not by the caller's FTZ/DAZ, which would act on some operations only) keeps results the same either way.
float flush_tiny(double x) noexcept { return std::fabs(x) < 0x1p-126 ? 0.0f : static_cast<float>(x); }

bool finite3(const float* v) noexcept { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

bool unit3(const float* v, double* out) noexcept;

// The methods that shade positional scenes (spanshade.h, after Method).
bool positional_method(Method m) noexcept {
  return m == Method::exact || m == Method::exact_ieee || m == Method::exact_naive || m == Method::adaptive ||
         m == Method::floor;
}

// A point or spot light's constants; the status of the first thing wrong with it.
Status prepare_positional_light(const Light& light, detail::PreparedLight& pl) noexcept {
  if (!finite3(light.position)) return Status::bad_light_position;
  const float* k = light.attenuation;
  if (!finite_nonneg(k[0]) || !finite_nonneg(k[1]) || !finite_nonneg(k[2]) || k[0] + k[1] + k[2] <= 0.0f) {
    return Status::bad_attenuation;
  }
  pl.positional = 1;
  for (int c = 0; c < 3; ++c) {
    pl.pos[c] = light.position[c];
    pl.att[c] = k[c];
  }
  pl.attenuated = !(k[0] == 1.0f && k[1] == 0.0f && k[2] == 0.0f);
  if (light.kind != LightKind::spot) return Status::ok;
  double axis[3];
  const float cutoff = light.spot_cutoff_deg;
  const bool cone = cutoff >= 0.0f && cutoff <= 90.0f;
  if (!unit3(light.spot_axis, axis) || !(cone || cutoff == 180.0f)) return Status::bad_spot;
  if (!std::isfinite(light.spot_exponent) || light.spot_exponent < 0.0f || light.spot_exponent > kMaxExponent) {
    return Status::bad_spot;
  }
  if (!cone) return Status::ok;  // 180 deg: no cone, a point light (OpenGL's convention)
  pl.spot = 1;
  for (int c = 0; c < 3; ++c) pl.spot_axis[c] = static_cast<float>(axis[c]);
  pl.spot_cos = static_cast<float>(std::cos(double(cutoff) * M_PI / 180.0));
  pl.spot_exponent = light.spot_exponent;
  return Status::ok;
}

// x, or 0 if x is a denormal: decided on the bits, so the caller's DAZ (which would read it as 0 in arithmetic
// only) cannot make prepare() accept or refuse a direction differently.
double normal_or_zero(float x) noexcept {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7F800000u) == 0 ? 0.0 : double{x};
}

// Unit vector in double; false for zero, NaN or Inf (denormal components count as 0).
bool unit3(const float* v, double* out) noexcept {
  double d[3];
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) return false;
    d[k] = normal_or_zero(v[k]);
  }
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  for (int k = 0; k < 3; ++k) out[k] = d[k] / len;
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
  const double budget = 0.98 * p.tolerance_lsb / 255.0;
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
  detail::ShaderState& state = detail::reset_state(*out);
  if (static_cast<unsigned>(setup.method) >= static_cast<unsigned>(kMethodCount)) return Status::bad_method;
  Isa isa = Isa::scalar;
  if (const Status s = resolve_isa(setup.isa, &isa); s != Status::ok) return s;
  if (static_cast<int>(setup.format) >= kPixelFormatCount) return Status::bad_format;
  // Denormal inputs count as 0 here, decided on their bits (normal_or_zero), so the caller's DAZ cannot change
  // what prepare() accepts.
  Material mat = setup.material;
  const float tolerance = static_cast<float>(normal_or_zero(setup.tolerance_lsb));
  if (!std::isfinite(tolerance) || tolerance < 0.0f) return Status::bad_tolerance;
  mat.exponent = static_cast<float>(normal_or_zero(mat.exponent));
  // 0 < n < 1: cos^n has an infinite slope at N.H = 0, so no float32 kernel can bound its error there.
  const bool fractional_below_one = mat.exponent > 0.0f && mat.exponent < 1.0f;
  if (!std::isfinite(mat.exponent) || mat.exponent < 0.0f || mat.exponent > kMaxExponent || fractional_below_one) {
    return Status::bad_exponent;
  }
  if (!finite_nonneg(mat.ambient) || !finite_nonneg(mat.diffuse) || !finite_nonneg(mat.specular) ||
      mat.ambient > kMaxCoefficient) {
    return Status::bad_coefficient;
  }
  for (float c : mat.colour) {
    if (!finite_nonneg(c) || c > 1.0f) return Status::bad_coefficient;
  }
  if (setup.light_count < 1 || setup.light_count > kMaxLights) return Status::bad_light_count;
  const ViewerKind viewer = setup.viewer.kind;
  if (viewer != ViewerKind::infinite && viewer != ViewerKind::half_vector && viewer != ViewerKind::local) {
    return Status::unsupported_viewer;
  }
  bool positional = viewer == ViewerKind::local;
  for (int l = 0; l < setup.light_count; ++l) {
    const LightKind kind = setup.lights[l].kind;
    if (kind != LightKind::directional && kind != LightKind::point && kind != LightKind::spot) {
      return Status::unsupported_light;
    }
    if (kind != LightKind::directional) positional = true;
  }
  // half_vector gives H per light: it has no meaning once L varies over the surface.
  if (positional && viewer == ViewerKind::half_vector) return Status::unsupported_viewer;
  double view[3] = {0, 0, 1};
  if (viewer == ViewerKind::infinite && !unit3(setup.viewer.direction, view)) {
    return Status::bad_light_direction;
  }
  if (viewer == ViewerKind::local && !finite3(setup.viewer.position)) return Status::bad_light_position;

  detail::Prepared& p = state.prepared;
  p.light_count = setup.light_count;
  p.specular = false;
  p.positional = positional;
  p.local_viewer = viewer == ViewerKind::local;
  for (int k = 0; k < 3; ++k) {
    p.eye[k] = p.local_viewer ? setup.viewer.position[k] : 0.0f;
    p.view[k] = static_cast<float>(view[k]);
  }
  for (int l = 0; l < setup.light_count; ++l) {
    const Light& light = setup.lights[l];
    if (!finite_nonneg(light.intensity)) return Status::bad_coefficient;
    detail::PreparedLight& pl = p.lights[l];
    pl = detail::PreparedLight{};
    double L[3] = {0, 0, 0}, H[3] = {0, 0, 0};
    if (light.kind == LightKind::directional) {
      if (!unit3(light.direction, L)) return Status::bad_light_direction;
      if (viewer == ViewerKind::half_vector) {
        if (!unit3(setup.half_vectors[l], H)) return Status::bad_light_direction;
      } else if (viewer == ViewerKind::infinite) {
        // H = normalize(L + V) in double: rounding the sum to float first loses H when L is nearly -V.
        // L = -V: no half vector exists and the highlight can never face the viewer; leave H = 0.
        const double sum[3] = {L[0] + view[0], L[1] + view[1], L[2] + view[2]};
        const double len = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
        for (int k = 0; k < 3; ++k) H[k] = len > 1e-300 ? sum[k] / len : 0.0;
      }
      for (int k = 0; k < 3; ++k) pl.pos[k] = static_cast<float>(L[k]);
    } else {
      if (const Status st = prepare_positional_light(light, pl); st != Status::ok) return st;
    }
    for (int k = 0; k < 3; ++k) {
      pl.l[k] = flush_tiny(L[k]);
      pl.h[k] = flush_tiny(H[k]);
    }
    // Products beyond kMaxCoefficient are refused: the kernels' sums of kd (L.P) over a span's normals would
    // overflow float (issue 14 item 6: intensity FLT_MAX shaded 1 where N.L < 0).
    const double intensity = normal_or_zero(light.intensity);
    const double kd = normal_or_zero(mat.diffuse) * intensity, ks = normal_or_zero(mat.specular) * intensity;
    if (!(kd <= kMaxCoefficient) || !(ks <= kMaxCoefficient)) return Status::bad_coefficient;
    pl.kd = flush_tiny(kd);
    pl.ks = flush_tiny(ks);
    if (pl.ks > 0.0f) p.specular = true;
  }
  if (positional && !positional_method(setup.method)) return Status::unsupported_method;
  for (int l = setup.light_count; l < kMaxLights; ++l) p.lights[l] = detail::PreparedLight{};
  p.ambient = flush_tiny(mat.ambient);
  // The kernels pack colour[c] into bits 8c; BGRA is RGBA with the R and B colours swapped, nothing else.
  const bool bgra = setup.format == PixelFormat::bgra8;
  for (int k = 0; k < 3; ++k) p.colour[k] = flush_tiny(mat.colour[bgra ? 2 - k : k]);
  p.exponent = mat.exponent;
  const bool integral = std::floor(mat.exponent) == mat.exponent;
  p.int_exponent = integral ? static_cast<std::int32_t>(mat.exponent) : -1;
  p.tolerance_lsb = tolerance;
  p.method = setup.method;
  p.isa = isa;
  prepare_adaptive(setup, p);

  const detail::Variant material = !p.specular ? detail::Variant::diffuse
                                   : integral  ? detail::Variant::specular_int
                                               : detail::Variant::specular_general;
  const detail::Variant variant =
      static_cast<detail::Variant>(static_cast<int>(material) + (p.light_count == 1 ? detail::kOneLightVariants : 0));
  const detail::KernelTable* table = detail::table_for(isa);
  // adaptive with no budget (tolerance 0, or one that rounds to 0 in float) is exact: it takes exact's kernels,
  // so "tolerance 0 shades like exact" holds bit for bit (a tier-0 bound of 0 could otherwise still pass).
  const Method kernel = setup.method == Method::adaptive && !(p.budget > 0.0f) ? Method::exact : setup.method;
  if (positional) {
    bool factors = false;
    for (int l = 0; l < p.light_count; ++l) factors = factors || p.lights[l].attenuated || p.lights[l].spot;
    const int row = detail::positional_row(kernel);
    const int scene = detail::positional_scene(p.local_viewer, factors);
    state.fn = table->positional_fns[row][static_cast<int>(material)][scene];
    state.triangle_fn = table->positional_triangle_fns[row][static_cast<int>(material)][scene];
  } else {
    state.fn = table->fns[static_cast<int>(kernel)][static_cast<int>(variant)];
    state.triangle_fn = table->triangle_fns[static_cast<int>(kernel)][static_cast<int>(variant)];
  }
  state.magic = detail::kShaderMagic;
  return Status::ok;
}

bool shader_prepared(const Shader& shader) noexcept { return detail::is_prepared(shader); }
Isa shader_isa(const Shader& shader) noexcept {
  return detail::is_prepared(shader) ? detail::state_of(shader).prepared.isa : Isa::best;
}
Method shader_method(const Shader& shader) noexcept {
  return detail::is_prepared(shader) ? detail::state_of(shader).prepared.method : Method::exact;
}

Span span_between(std::int32_t count, const float na[3], const float nb[3]) noexcept {
  Span s;
  s.count = count;
  // In double: nb - na of floats near FLT_MAX overflows float (issue 14 item 3: dn.x = -inf), and one rounding
  // of the step is more accurate than three. If the step itself is beyond float range (count 2, ends of opposite
  // sign near FLT_MAX), both normals are halved: the same directions, which is all that shading uses.
  const double steps = count > 1 ? double(count - 1) : 0.0;
  double dn[3];
  int halve = 0;
  for (int k = 0; k < 3; ++k) {
    dn[k] = steps > 0.0 ? (double(nb[k]) - double(na[k])) / steps : 0.0;
    if (std::fabs(dn[k]) > 0x1.fffffep127 && std::isfinite(dn[k])) halve = 1;
  }
  for (int k = 0; k < 3; ++k) {
    s.n0[k] = static_cast<float>(std::ldexp(double(na[k]), -halve));
    s.dn[k] = static_cast<float>(std::ldexp(dn[k], -halve));
  }
  return s;
}

Status shade_span(const Shader& shader, const Span& span, float* intensity, std::uint32_t* rgba) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (span.count < 0 || span.count > kMaxSpanPixels) return Status::bad_count;
  if (span.count == 0) return Status::ok;
  const SpanJob job{span, intensity, rgba};
  const detail::ShaderState& state = detail::state_of(shader);
  state.fn(state.prepared, &job, 1);
  return Status::ok;
}

Status shade_spans(const Shader& shader, const SpanJob* jobs, std::int32_t n) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (jobs == nullptr) return Status::null_argument;
  // Every count first (the failure rule of every entry point: a bad job shades no job).
  for (std::int32_t k = 0; k < n; ++k) {
    if (jobs[k].span.count < 0 || jobs[k].span.count > kMaxSpanPixels) return Status::bad_count;
  }
  const detail::ShaderState& state = detail::state_of(shader);
  state.fn(state.prepared, jobs, n);
  return Status::ok;
}

Status shade_triangle(const Shader& shader, const Triangle& tri, const TriangleSpan* spans, std::int32_t n) noexcept {
  if (!detail::is_prepared(shader)) return Status::bad_shader;
  if (n <= 0) return Status::ok;
  if (spans == nullptr) return Status::null_argument;
  // Every count first: the triangle's setup is shared by its spans, so a bad one shades none of them.
  for (std::int32_t k = 0; k < n; ++k) {
    if (spans[k].count < 0 || spans[k].count > kMaxSpanPixels) return Status::bad_count;
  }
  const detail::ShaderState& state = detail::state_of(shader);
  state.triangle_fn(state.prepared, tri, spans, n);
  return Status::ok;
}

}  // namespace spanshade
