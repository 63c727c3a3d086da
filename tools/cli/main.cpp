// spanshade: the command-line front end. `spanshade --help` lists the subcommands.
#include <cstdio>
#include <cstring>

#include "command.hpp"

namespace spanshade::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
}  // namespace
Register::Register(Command c) { registry().push_back(c); }
const std::vector<Command>& commands() { return registry(); }
}  // namespace spanshade::cli

namespace {
void usage(std::FILE* to) {
  std::fprintf(to,
               "spanshade: SIMD Phong shading of raster spans with adaptive normalization\n\n"
               "usage: spanshade <command> [options]   (spanshade <command> --help for its options)\n\n"
               "commands:\n");
  for (const auto& c : spanshade::cli::commands()) std::fprintf(to, "  %-10s %s\n", c.name, c.summary);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : spanshade::cli::commands()) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(spanshade::cli::Args(argv + 2, argv + argc));
  }
  std::fprintf(stderr, "spanshade: unknown command '%s' (see spanshade --help)\n", argv[1]);
  return 2;
}
