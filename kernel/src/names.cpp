// Names of methods, ISAs and statuses: one spelling each, used by the API, CLI, tests and benchmarks.
#include <cstring>

#include <spanshade/spanshade.h>

namespace spanshade {
namespace {
constexpr const char* kMethodNames[kMethodCount] = {"exact-naive", "exact",     "exact-ieee", "gouraud", "lyon",
                                                    "angular",     "bisection", "adaptive",   "floor"};
constexpr const char* kIsaNames[kIsaCount] = {"scalar", "sse41", "avx2", "avx512", "neon"};
}  // namespace

const char* method_name(Method m) noexcept {
  const auto i = static_cast<unsigned>(m);
  return i < static_cast<unsigned>(kMethodCount) ? kMethodNames[i] : "unknown";
}

bool method_from_name(const char* name, Method* out) noexcept {
  if (name == nullptr || out == nullptr) return false;
  for (int i = 0; i < kMethodCount; ++i) {
    if (std::strcmp(name, kMethodNames[i]) == 0) {
      *out = static_cast<Method>(i);
      return true;
    }
  }
  return false;
}

bool method_uses_tolerance(Method m) noexcept { return m == Method::adaptive; }

const char* pixel_format_name(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::rgba8: return "rgba8";
    case PixelFormat::bgra8: return "bgra8";
  }
  return "unknown";
}

const char* float_format_name(FloatFormat f) noexcept {
  switch (f) {
    case FloatFormat::intensity: return "intensity";
    case FloatFormat::two_terms: return "two-terms";
  }
  return "unknown";
}

const char* isa_name(Isa isa) noexcept {
  if (isa == Isa::best) return "best";
  const auto i = static_cast<unsigned>(isa);
  return i < static_cast<unsigned>(kIsaCount) ? kIsaNames[i] : "unknown";
}

bool isa_from_name(const char* name, Isa* out) noexcept {
  if (name == nullptr || out == nullptr) return false;
  if (std::strcmp(name, "best") == 0) {
    *out = Isa::best;
    return true;
  }
  for (int i = 0; i < kIsaCount; ++i) {
    if (std::strcmp(name, kIsaNames[i]) == 0) {
      *out = static_cast<Isa>(i);
      return true;
    }
  }
  return false;
}

const char* status_message(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::bad_method: return "unknown shading method";
    case Status::bad_isa: return "unknown ISA";
    case Status::isa_not_compiled: return "the requested ISA is not compiled into this build of spanshade";
    case Status::isa_not_supported: return "the requested ISA is not supported by this CPU or operating system";
    case Status::bad_env_isa: return "SPANSHADE_ISA names no ISA (expected scalar, sse41, avx2, avx512 or neon)";
    case Status::env_isa_not_supported:
      return "SPANSHADE_ISA names an ISA this CPU or operating system does not support";
    case Status::bad_tolerance: return "tolerance_lsb must be finite and >= 0";
    case Status::bad_exponent: return "exponent must be 0 or a finite number in [1, 4096]";
    case Status::bad_coefficient:
      return "ambient, diffuse, specular and light intensity must be finite and >= 0, every colour channel in [0, 1] "
             "(ambient_colour: or all three negative), and ambient, "
             "diffuse * intensity and specular * intensity at most kMaxCoefficient (2^64)";
    case Status::bad_light_count: return "light_count must be in [1, kMaxLights]";
    case Status::bad_light_direction: return "light, view and half vectors must be finite and non-zero";
    case Status::unsupported_light: return "unknown light kind (expected directional, point or spot)";
    case Status::unsupported_viewer: return "unknown viewer kind, or half_vector with a point or spot light";
    case Status::null_argument: return "a required pointer argument is null";
    case Status::bad_count: return "span count must be in [0, kMaxSpanPixels]";
    case Status::bad_shader: return "the Shader was not filled by prepare()";
    case Status::bad_light_position:
      return "point and spot light positions and the local viewer position must be finite";
    case Status::bad_attenuation: return "attenuation k_c, k_l, k_q must be finite and >= 0, not all zero";
    case Status::bad_spot:
      return "spot axis must be finite and non-zero, cut-off in [0, 90] degrees or 180, exponent in [0, 4096]";
    case Status::unsupported_method:
      return "this method does not shade point or spot lights or a local viewer (use exact, exact-ieee, exact-naive, "
             "adaptive or floor)";
    case Status::bad_format: return "format out of range (rgba8 or bgra8) or float_format (intensity or two-terms)";
  }
  return "unknown status";
}

}  // namespace spanshade
