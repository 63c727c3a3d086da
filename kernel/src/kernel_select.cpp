// The kernels a prepared setup shades with, chosen once per draw call from the ISA's table: by method, and by
// material and light count (directional scenes) or by scene kind (positional ones).
#include "dispatch.hpp"
#include "prepare_steps.hpp"

namespace spanshade::detail {

void select_kernels(Method method, const Prepared& p, SpanFn* fn, TriangleFn* triangle_fn) noexcept {
  const bool integral = p.int_exponent >= 0;
  const Variant material = !p.specular ? Variant::diffuse
                           : integral  ? Variant::specular_int
                                       : Variant::specular_general;
  const Variant variant =
      static_cast<Variant>(static_cast<int>(material) + (p.light_count == 1 ? kOneLightVariants : 0));
  const KernelTable* table = table_for(p.isa);
  // adaptive with no budget (tolerance 0, or one that rounds to 0 in float) is exact: it takes exact's kernels,
  // so "tolerance 0 shades like exact" holds bit for bit (a tier-0 bound of 0 could otherwise still pass).
  const Method kernel = method == Method::adaptive && !(p.budget > 0.0f) ? Method::exact : method;
  if (p.positional) {
    bool factors = false;
    for (int l = 0; l < p.light_count; ++l) factors = factors || p.lights[l].attenuated || p.lights[l].spot;
    const int row = positional_row(kernel);
    const int scene = positional_scene(p.local_viewer, factors);
    *fn = table->positional_fns[row][static_cast<int>(material)][scene];
    *triangle_fn = table->positional_triangle_fns[row][static_cast<int>(material)][scene];
  } else {
    *fn = table->fns[static_cast<int>(kernel)][static_cast<int>(variant)];
    *triangle_fn = table->triangle_fns[static_cast<int>(kernel)][static_cast<int>(variant)];
  }
}

void select_short_span_kernel(Method method, const Prepared& p, SpanFn* fn, std::int32_t* below) noexcept {
  *fn = nullptr;
  *below = 0;
  if (method != Method::adaptive || !(p.budget > 0.0f)) return;
  TriangleFn unused;
  select_kernels(Method::exact, p, fn, &unused);
  *below = table_for(p.isa)->adaptive_exact_below[p.positional ? 1 : 0];
}

}  // namespace spanshade::detail
