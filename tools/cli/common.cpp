#include "common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace spanshade::cli {

Options::Options(const Args& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      const auto eq = a.find('=');
      if (eq != std::string::npos) {
        flags_.emplace_back(a.substr(0, eq), a.substr(eq + 1));
      } else if (i + 1 < args.size() && (args[i + 1].size() < 2 || args[i + 1].compare(0, 2, "--") != 0)) {
        flags_.emplace_back(a, args[i + 1]);
        ++i;
      } else {
        flags_.emplace_back(a, std::nullopt);
      }
    } else if (a == "-o" && i + 1 < args.size()) {
      flags_.emplace_back("-o", args[++i]);
    } else {
      positional_.push_back(a);
    }
  }
}

bool Options::has(const std::string& flag) const {
  for (const auto& f : flags_) {
    if (f.first == flag) return true;
  }
  return false;
}

std::optional<std::string> Options::value(const std::string& flag) const {
  for (auto it = flags_.rbegin(); it != flags_.rend(); ++it) {
    if (it->first == flag) return it->second;
  }
  return std::nullopt;
}

std::vector<std::string> Options::values(const std::string& flag) const {
  std::vector<std::string> out;
  for (const auto& f : flags_) {
    if (f.first == flag && f.second) out.push_back(*f.second);
  }
  return out;
}

std::string Options::unknown(const std::vector<std::string>& known) const {
  for (const auto& f : flags_) {
    bool ok = false;
    for (const auto& k : known) ok = ok || f.first == k;
    if (!ok) return f.first;
  }
  return {};
}

int fail(const char* cmd, const std::string& message) {
  std::fprintf(stderr, "spanshade %s: %s\n", cmd, message.c_str());
  return 2;
}

bool parse_isa(const std::string& text, Isa* out, std::string* error) {
  if (!isa_from_name(text.c_str(), out)) {
    *error = "unknown ISA '" + text + "' (expected scalar, sse41, avx2, avx512 or best)";
    return false;
  }
  return check_isa(*out, error);
}

bool check_isa(Isa isa, std::string* error) {
  if (isa == Isa::best) {
    if (default_isa_status() != Status::ok) {
      *error = status_message(default_isa_status());
      return false;
    }
    return true;
  }
  if (!isa_compiled(isa)) {
    *error = std::string("ISA '") + isa_name(isa) + "' is not compiled into this build";
    return false;
  }
  if (!isa_supported(isa)) {
    *error = std::string("ISA '") + isa_name(isa) + "' is not supported by this CPU or operating system";
    return false;
  }
  return true;
}

bool parse_method(const std::string& text, Method* out, std::string* error) {
  if (!method_from_name(text.c_str(), out)) {
    *error = "unknown method '" + text + "' (see spanshade methods)";
    return false;
  }
  return true;
}

bool parse_float(const std::string& text, float* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) return false;
  *out = v;
  return true;
}

bool parse_int(const std::string& text, long long min, long long max, long long* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || v < min || v > max) return false;
  *out = v;
  return true;
}

ShadingSetup material_setup(bool specular) {
  ShadingSetup s;
  s.material.ambient = 0.1f;
  s.material.diffuse = specular ? 0.6f : 0.9f;
  s.material.specular = specular ? 0.3f : 0.0f;
  s.material.exponent = 32.0f;
  s.material.colour[0] = 0.85f;
  s.material.colour[1] = 0.75f;
  s.material.colour[2] = 0.55f;
  // One colour for every term (rgba = I times the colour: one kernel call), the material llvmpipe's shader and
  // the lean loops shade too; the colour model's passes are timed on their own (bench `colour`).
  for (int c = 0; c < 3; ++c) s.material.specular_colour[c] = s.material.colour[c];
  // Light from the upper left, in front; viewer along +z (view space).
  s.lights[0].direction[0] = -0.4f;
  s.lights[0].direction[1] = 0.6f;
  s.lights[0].direction[2] = 0.7f;
  s.light_count = 1;
  s.viewer.direction[0] = 0.0f;
  s.viewer.direction[1] = 0.0f;
  s.viewer.direction[2] = 1.0f;
  return s;
}

}  // namespace spanshade::cli
