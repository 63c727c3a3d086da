// Each light's constants for the kernels: unit L and H in double, kd and ks, and a point or spot light's
// position, attenuation and cone.
#include <cmath>

#include "prepare_steps.hpp"
#include "setup_checks.hpp"

namespace spanshade::detail {
namespace {

// A point or spot light's constants; the status of the first thing wrong with it.
Status prepare_positional_light(const Light& light, PreparedLight& pl) noexcept {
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

}  // namespace

Status prepare_light(const ShadingSetup& setup, int l, const double view[3], PreparedLight& pl) noexcept {
  const Light& light = setup.lights[l];
  const ViewerKind viewer = setup.viewer.kind;
  if (!finite_nonneg(light.intensity) || !colour_ok(light.colour)) return Status::bad_coefficient;
  pl = PreparedLight{};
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
  // overflow float (intensity FLT_MAX would shade 1 where N.L < 0).
  const Material& mat = setup.material;
  const double intensity = normal_or_zero(light.intensity);
  const double kd = normal_or_zero(mat.diffuse) * intensity, ks = normal_or_zero(mat.specular) * intensity;
  if (!(kd <= kMaxCoefficient) || !(ks <= kMaxCoefficient)) return Status::bad_coefficient;
  pl.kd = flush_tiny(kd);
  pl.ks = flush_tiny(ks);
  return Status::ok;
}

}  // namespace spanshade::detail
