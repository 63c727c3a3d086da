// The `spanshade` CLI: one file per subcommand (cmd_<name>.cpp), each registering itself here.
#pragma once

#include <string>
#include <vector>

namespace spanshade::cli {

using Args = std::vector<std::string>;  // the subcommand's arguments, without program and subcommand name

struct Command {
  const char* name;
  const char* summary;  // one line for `spanshade --help`
  int (*run)(const Args& args);
};

// Registers a subcommand at static-initialization time (the cmd_*.cpp files are linked into the
// executable directly, so their registrars always run).
struct Register {
  explicit Register(Command c);
};
const std::vector<Command>& commands();

}  // namespace spanshade::cli
