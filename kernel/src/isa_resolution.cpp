// The ISA a ShadingSetup asks for, resolved once in prepare(): Isa::best is the process default (the best the
// CPU has, or SPANSHADE_ISA's); a named ISA must be compiled in and supported by this CPU and OS.
#include "prepare_steps.hpp"

namespace spanshade::detail {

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

}  // namespace spanshade::detail
