// prepare(): validate the shading setup once per draw call and derive everything the kernels need, so that no
// parameter is checked per span or per pixel. Its steps (the ISA, each light, adaptive's budget, the kernels)
// are in the files prepare_steps.hpp names; the checks of single values in setup_checks.cpp.
#include <cmath>

#include "prepare_steps.hpp"
#include "setup_checks.hpp"

namespace spanshade {
namespace {

// The methods that shade positional scenes (spanshade.h, after Method).
bool positional_method(Method m) noexcept {
  return m == Method::exact || m == Method::exact_ieee || m == Method::exact_naive || m == Method::adaptive ||
         m == Method::floor;
}

}  // namespace

Status prepare(const ShadingSetup& setup, Shader* out) noexcept {
  using detail::finite3;
  using detail::finite_nonneg;
  using detail::flush_tiny;
  using detail::normal_or_zero;
  if (out == nullptr) return Status::null_argument;
  detail::ShaderState& state = detail::reset_state(*out);
  if (static_cast<unsigned>(setup.method) >= static_cast<unsigned>(kMethodCount)) return Status::bad_method;
  Isa isa = Isa::scalar;
  if (const Status s = detail::resolve_isa(setup.isa, &isa); s != Status::ok) return s;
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
  if (!detail::colour_ok(mat.colour) || !detail::colour_ok(mat.specular_colour)) return Status::bad_coefficient;
  if (!detail::ambient_is_diffuse(mat) && !detail::colour_ok(mat.ambient_colour)) return Status::bad_coefficient;
  if (static_cast<int>(setup.float_format) >= kFloatFormatCount) return Status::bad_format;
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
  if (viewer == ViewerKind::infinite && !detail::unit3(setup.viewer.direction, view)) {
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
    if (const Status st = detail::prepare_light(setup, l, view, p.lights[l]); st != Status::ok) return st;
    if (p.lights[l].ks > 0.0f) p.specular = true;
  }
  if (positional && !positional_method(setup.method)) return Status::unsupported_method;
  for (int l = setup.light_count; l < kMaxLights; ++l) p.lights[l] = detail::PreparedLight{};
  p.ambient = flush_tiny(mat.ambient);
  p.exponent = mat.exponent;
  const bool integral = std::floor(mat.exponent) == mat.exponent;
  p.int_exponent = integral ? static_cast<std::int32_t>(mat.exponent) : -1;
  p.tolerance_lsb = tolerance;
  p.method = setup.method;
  p.isa = isa;
  detail::prepare_adaptive(setup.method, p);
  detail::select_kernels(setup.method, p, &state.fn, &state.triangle_fn);
  detail::select_short_span_kernel(setup.method, p, &state.short_fn, &state.short_below);
  detail::prepare_passes(setup, state);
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

}  // namespace spanshade
