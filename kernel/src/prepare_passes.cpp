// The colour model (spanshade.h) on kernels that compute one intensity per pixel. Channel c of the rgba output
// is the grey shading with its own coefficients (ambient A_c, kd_l D_c C_l,c, ks_l S_c C_l,c), so where every
// channel's coefficients are one common set times a factor s_c, one kernel call shades all of them (rgba =
// I s_c, Prepared::colour). Any other setup becomes a list of passes, each an ordinary grey shading: one per
// distinct channel (merging its bytes into the packed words), and two_terms' two factors.
#include <cfloat>

#include "prepare_steps.hpp"
#include "setup_checks.hpp"

namespace spanshade::detail {
namespace {

// One channel's coefficients: ambient, then per light kd and ks.
struct ChannelCoefficients {
  double ambient;
  double kd[kMaxLights];
  double ks[kMaxLights];
  bool operator==(const ChannelCoefficients& o) const noexcept {
    for (int l = 0; l < kMaxLights; ++l) {
      if (kd[l] != o.kd[l] || ks[l] != o.ks[l]) return false;
    }
    return ambient == o.ambient;
  }
};

ChannelCoefficients channel(const ShadingSetup& setup, const Prepared& grey, int c) noexcept {
  const Material& m = setup.material;
  // Denormal colours count as 0 (normal_or_zero), so the caller's DAZ cannot change the passes.
  const double diffuse = normal_or_zero(m.colour[c]);
  ChannelCoefficients k{};
  k.ambient = double(grey.ambient) * (ambient_is_diffuse(m) ? diffuse : normal_or_zero(m.ambient_colour[c]));
  for (int l = 0; l < grey.light_count; ++l) {
    const double light = normal_or_zero(setup.lights[l].colour[c]);
    k.kd[l] = double(grey.lights[l].kd) * diffuse * light;
    k.ks[l] = double(grey.lights[l].ks) * normal_or_zero(m.specular_colour[c]) * light;
  }
  return k;
}

// The factor s with k = s * (the grey coefficients), if there is one (0 where everything is 0).
bool common_factor(const ChannelCoefficients& k, const Prepared& grey, double* s) noexcept {
  bool found = false;
  const auto agree = [&](double scaled, double base) {
    if (base == 0.0) return true;
    if (!found) {
      *s = scaled / base;
      found = true;
    }
    return scaled == *s * base;
  };
  bool ok = agree(k.ambient, grey.ambient);
  for (int l = 0; l < grey.light_count; ++l) {
    ok = ok && agree(k.kd[l], grey.lights[l].kd) && agree(k.ks[l], grey.lights[l].ks);
  }
  if (!found) *s = 0.0;
  return ok;
}

// grey's constants with the given coefficients, writing the float output clamped at `top` (rgba: 255 I).
Prepared with_coefficients(const Prepared& grey, const ChannelCoefficients& k, float top) noexcept {
  Prepared p = grey;
  p.ambient = flush_tiny(k.ambient);
  p.specular = false;
  for (int l = 0; l < grey.light_count; ++l) {
    p.lights[l].kd = flush_tiny(k.kd[l]);
    p.lights[l].ks = flush_tiny(k.ks[l]);
    if (p.lights[l].ks > 0.0f) p.specular = true;
  }
  for (float& c : p.colour) c = 1.0f;
  p.top = top;
  p.rgba_keep = 0;
  return p;
}

ShadingPass& add_pass(ShaderState& state, const Prepared& p, int float_plane, bool writes_rgba) noexcept {
  ShadingPass& pass = state.passes[state.pass_count++];
  pass.prepared = p;
  pass.prepared.generic_output = p.top != 1.0f;
  prepare_adaptive(p.method, pass.prepared);
  select_kernels(p.method, pass.prepared, &pass.fn, &pass.triangle_fn);
  pass.float_plane = static_cast<std::int8_t>(float_plane);
  pass.writes_rgba = writes_rgba;
  pass.rgba_plane = -1;
  pass.merge_keep = 0;
  return pass;
}

}  // namespace

void prepare_passes(const ShadingSetup& setup, ShaderState& state) noexcept {
  Prepared& grey = state.prepared;
  const bool bgra = setup.format == PixelFormat::bgra8;
  ChannelCoefficients k[3];
  double factor[3];
  bool proportional = true;
  for (int c = 0; c < 3; ++c) {
    k[c] = channel(setup, grey, c);
    proportional = common_factor(k[c], grey, &factor[c]) && proportional;
  }
  // The kernels pack colour[b] into bits 8b; BGRA is RGBA with the R and B channels swapped, nothing else.
  const auto byte_of = [bgra](int c) { return bgra ? 2 - c : c; };
  for (int c = 0; c < 3; ++c) grey.colour[byte_of(c)] = proportional ? flush_tiny(factor[c]) : 1.0f;
  grey.top = 1.0f;
  grey.rgba_keep = 0;
  grey.generic_output = false;
  state.pass_count = 0;
  const bool two_terms = setup.float_format == FloatFormat::two_terms;
  if (proportional && !two_terms) return;  // one kernel call: the common case

  if (two_terms) {
    ChannelCoefficients diffuse{}, specular{};
    diffuse.ambient = grey.ambient;
    for (int l = 0; l < grey.light_count; ++l) {
      diffuse.kd[l] = grey.lights[l].kd;
      specular.ks[l] = grey.lights[l].ks;
    }
    add_pass(state, with_coefficients(grey, diffuse, FLT_MAX), 0, false);
    add_pass(state, with_coefficients(grey, specular, FLT_MAX), 1, false);
  } else {
    add_pass(state, grey, 0, false);
  }
  if (proportional) {
    add_pass(state, grey, -1, true);
    return;
  }
  // One pass per distinct channel, packed from their planes (or, for long spans, the first storing whole words
  // and the later ones merging their bytes).
  bool done[3] = {false, false, false};
  int planes = 0;
  for (int c = 0; c < 3; ++c) {
    state.channel_byte[c] = static_cast<std::uint8_t>(byte_of(c));
    if (done[c]) continue;
    std::uint32_t bytes = 0;
    for (int d = c; d < 3; ++d) {
      if (!done[d] && k[d] == k[c]) {
        done[d] = true;
        bytes |= 0xFFu << (8 * byte_of(d));
        state.channel_plane[d] = static_cast<std::int8_t>(planes);
      }
    }
    ShadingPass& pass = add_pass(state, with_coefficients(grey, k[c], 1.0f), -1, false);
    pass.rgba_plane = static_cast<std::int8_t>(planes++);
    pass.merge_keep = c == 0 ? 0u : ~bytes;
  }
}

}  // namespace spanshade::detail
