// spanshade methods: the eight shading methods, one name per line (the names the API, CLI, tests and
// benchmarks use). --all adds `floor`, the no-normalization speed floor the benchmarks time.
#include <cstdio>

#include "common.hpp"

namespace spanshade::cli {
namespace {

const char* describe(Method m) {
  switch (m) {
    case Method::exact_naive: return "per-pixel normalize: one sqrt, three divisions (the paper's baseline)";
    case Method::exact: return "dot form, one rsqrt + Newton step per pixel (the strongest exact kernel)";
    case Method::exact_ieee: return "dot form with IEEE sqrt and division: bit-identical on every ISA";
    case Method::gouraud: return "intensity interpolated between the exactly shaded span ends";
    case Method::lyon: return "3-term Taylor series of 1/sqrt(P.P) (direction exact, length approximate)";
    case Method::angular: return "sphere-angle recurrence between the unit ends, stable form (slerp)";
    case Method::bisection: return "bisection z <- sqrt(2+z) down to pixel level (slerp)";
    case Method::adaptive: return "the paper's adaptive bisection with docs/MATH.md's corrections; error <= tolerance";
    case Method::floor: return "no normalization at all: the speed floor (unbounded error; benchmarks only)";
  }
  return "";
}

int run(const Args& args) {
  Options opt(args);
  if (opt.has("--help")) {
    std::printf("usage: spanshade methods [--all] [--verbose]\n");
    return 0;
  }
  if (const std::string bad = opt.unknown({"--all", "--verbose"}); !bad.empty()) {
    return fail("methods", "unknown option " + bad);
  }
  const int count = opt.has("--all") ? kMethodCount : kShadingMethodCount;
  for (int i = 0; i < count; ++i) {
    const auto m = static_cast<Method>(i);
    if (opt.has("--verbose")) {
      std::printf("%-12s %s\n", method_name(m), describe(m));
    } else {
      std::printf("%s\n", method_name(m));
    }
  }
  return 0;
}

const Register reg{{"methods", "list the shading methods", &run}};

}  // namespace
}  // namespace spanshade::cli
