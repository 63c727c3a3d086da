// Helpers shared by the CLI subcommands: option parsing and the shading setups the tools use.
#pragma once

#include <spanshade/spanshade.h>

#include <optional>
#include <string>

#include "command.hpp"

namespace spanshade::cli {

// Simple option scanner: flags are "--name value" or "--name=value"; the rest are positional.
class Options {
 public:
  explicit Options(const Args& args);
  bool has(const std::string& flag) const;                          // --flag present (with or without value)
  std::optional<std::string> value(const std::string& flag) const;  // its value, if any
  std::vector<std::string> values(const std::string& flag) const;   // every value of a repeated flag, in order
  const std::vector<std::string>& positional() const { return positional_; }
  // Flags seen that are not in `known` (for a clear "unknown option" error); empty if all known.
  std::string unknown(const std::vector<std::string>& known) const;

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> flags_;
  std::vector<std::string> positional_;
};

// Prints "spanshade <cmd>: <message>" to stderr and returns exit status 2.
int fail(const char* cmd, const std::string& message);

// Parse --isa / --method values; on error write a one-line message to *error and return false.
bool parse_isa(const std::string& text, Isa* out, std::string* error);
bool parse_method(const std::string& text, Method* out, std::string* error);
bool parse_float(const std::string& text, float* out);
bool parse_int(const std::string& text, long long min, long long max, long long* out);

// The two materials the tools and benchmarks use: "diffuse" (ambient 0.1, diffuse 0.9) and
// "specular" (ambient 0.1, diffuse 0.6, specular 0.3, n = 32). One directional light, infinite viewer.
ShadingSetup material_setup(bool specular);

// Resolves and checks the ISA a command will use: a forced ISA the CPU lacks is an error, never a fallback.
bool check_isa(Isa isa, std::string* error);

}  // namespace spanshade::cli
