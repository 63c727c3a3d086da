// The configurations `spanshade bench` times side by side: every method x ISA, and for the methods that
// take a tolerance (method_uses_tolerance: only `adaptive`) every tolerance. `floor` is among them.
#pragma once

#include <spanshade/spanshade.h>

#include <cmath>
#include <string>
#include <vector>

namespace spanshade::bench {

struct Config {
  Method method;
  Isa isa;
  float tolerance_lsb;  // NaN for a method that takes none
  Shader shader;
};

// Prepares every configuration from a material setup. False with *error on the first prepare() failure.
bool make_configs(const ShadingSetup& material, const std::vector<Isa>& isas, const std::vector<float>& tolerances,
                  std::vector<Config>* out, std::string* error);

// "adaptive@0.5/avx2", for progress and error messages.
std::string config_label(const Config& c);

// The header's error bound for the method, in LSB; negative if it states none (gouraud, lyon, ...).
double contract_lsb(Method m, float tolerance_lsb);

// The methods whose own limit is slerp between the unit span ends (their error is also taken against it).
bool slerp_based(Method m);

}  // namespace spanshade::bench
