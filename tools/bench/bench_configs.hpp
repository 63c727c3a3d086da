// The configurations `spanshade bench` times side by side: every method x ISA, and for the methods that
// take a tolerance (method_uses_tolerance: only `adaptive`) every tolerance. `floor` is among them. Each
// through both entry points: shade_spans() (the frame's runs, one batch per row) and shade_triangle() (the
// runs grouped by triangle) for the methods that run on the triangle's planes; the others would run the very
// same span kernels there. `exact` and `adaptive` (at the default tolerance) also through the per-span entries
// a host with a per-span hook has: one shade_span() call per run ("span") and a SpanQueue fed one run at a
// time ("queue").
#pragma once

#include <spanshade/spanshade.h>

#include <cmath>
#include <string>
#include <vector>

namespace spanshade::bench {

enum class Entry { spans, triangles, span, queue };
const char* entry_name(Entry e);  // "spans", "triangles", "span", "queue"

struct Config {
  Method method;
  Isa isa;
  float tolerance_lsb;  // NaN for a method that takes none
  Shader shader;
  Entry entry = Entry::spans;
};

// Methods whose shade_triangle() runs on the triangle's planes (the kernel's own list: method_traits.hpp).
bool runs_on_triangle_planes(Method m);
// Methods timed through the per-span entries too ("span", "queue"): exact, the baseline, and adaptive.
bool timed_per_span(Method m);

// Prepares every configuration from a material setup. False with *error on the first prepare() failure.
bool make_configs(const ShadingSetup& material, const std::vector<Isa>& isas, const std::vector<float>& tolerances,
                  std::vector<Config>* out, std::string* error);

// "adaptive@0.5/avx2/spans", for progress and error messages.
std::string config_label(const Config& c);

// The header's error bound for the method, in LSB; negative if it states none (gouraud, lyon, ...).
// exponent: the specular exponent n, or 0 for a diffuse-only material.
double contract_lsb(Method m, float tolerance_lsb, double exponent);

// The methods whose own limit is slerp between the unit span ends (their error is also taken against it).
bool slerp_based(Method m);

}  // namespace spanshade::bench
