// spanshade isas: the compiled, the supported and the active ISA, one per line; the active one's line
// contains the word "active". SPANSHADE_ISA changes the active one (an invalid value is an error).
#include <cstdio>

#include "common.hpp"

namespace spanshade::cli {
namespace {

int run(const Args& args) {
  Options opt(args);
  if (opt.has("--help")) {
    std::printf("usage: spanshade isas\n  lists each ISA with compiled / supported / active\n");
    return 0;
  }
  if (const std::string bad = opt.unknown({}); !bad.empty()) return fail("isas", "unknown option " + bad);
  const bool env_ok = default_isa_status() == Status::ok;
  for (int i = 0; i < kIsaCount; ++i) {
    const auto isa = static_cast<Isa>(i);
    std::printf("%-7s %s %s%s\n", isa_name(isa), isa_compiled(isa) ? "compiled" : "not-compiled",
                isa_supported(isa) ? "supported" : "unsupported", env_ok && default_isa() == isa ? " active" : "");
  }
  if (!env_ok) return fail("isas", status_message(default_isa_status()));
  return 0;
}

const Register reg{{"isas", "list compiled, supported and active ISAs", &run}};

}  // namespace
}  // namespace spanshade::cli
