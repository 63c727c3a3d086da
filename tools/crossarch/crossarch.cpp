// spanshade_crossarch: the cross-architecture check (x86 against AArch64) of the kernels' output contract.
//
//   spanshade_crossarch write FILE [--isa I]...   shades a fixed span set with every method, material and light
//                                                 count on each supported ISA (or the ones named), writes FILE
//   spanshade_crossarch compare A B [--require-isas I,J]
//                                                 every ISA of B against every ISA of A; exit 1 on a violation,
//                                                 on a configuration missing for an ISA of either file, or on an
//                                                 ISA named by --require-isas that B does not hold
//   spanshade_crossarch probe --isa I --method M --material diffuse|specular --count N
//                                                 shades one span of N pixels, 5 degrees between its ends (the
//                                                 instruction counts of tools/report/isa_loop_counts.py, which
//                                                 trace it under qemu: this binary is linked without PIE so its
//                                                 code has fixed addresses)
//
// The contract (spanshade.h): exact-ieee gives the same bytes (intensity and rgba) on every ISA and CPU for
// diffuse and integer exponents; every method stays within 1 LSB per rgba channel, adaptive too at tolerances up
// to 0.5 LSB (the default) and within 2 tolerance + 1 LSB above (each ISA within the tolerance of Phong; the ISAs
// may take different paths). The spans come from an
// integer generator (splitmix64) and exact float operations only, so both architectures shade the same inputs:
// random spans from nearly parallel ends to nearly opposite ones (the careful path), lengths 1 to 1100 (the
// partial vectors, the batch setup, bisection and segments), normals scaled by 2^k from denormal to 2^120 (the
// rescale path), zero-length pixels and NaN/Inf inputs (ambient). Every span is shaded both in batches
// (shade_spans), and the first kAloneSpans alone (shade_span), which takes another setup path.
//
// File format (little-endian): "spanshade-crossarch 1\n", then one block per (ISA, configuration): the ISA's
// name and the configuration's name as u32 length + bytes, the pixel count (u32), then per pixel the intensity's
// bits and the rgba word (u32 each). Configurations appear in the same order on every architecture.
#include <spanshade/spanshade.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace spanshade;

constexpr char kMagic[] = "spanshade-crossarch 1\n";
constexpr std::size_t kAloneSpans = 64;

// ---- the span set ----------------------------------------------------------------------------------------
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float unit() { return static_cast<float>(next() >> 40) * 0x1p-24f; }  // [0, 1), exact
  float symmetric() { return 2.0f * unit() - 1.0f; }                    // [-1, 1), exact
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

void random_vector(SplitMix64& rng, float* v) {
  do {
    for (int c = 0; c < 3; ++c) v[c] = rng.symmetric();
  } while (std::fabs(v[0]) + std::fabs(v[1]) + std::fabs(v[2]) < 0.25f);
}

int random_count(SplitMix64& rng) {  // mostly short, as on meshes (4-9 px median)
  const int r = rng.below(100);
  if (r < 70) return 1 + rng.below(16);
  if (r < 95) return 17 + rng.below(112);
  return 129 + rng.below(500);
}

std::vector<Span> span_set() {
  SplitMix64 rng{20240519};
  std::vector<Span> spans;
  // Ends from nearly parallel to nearly opposite: nb = na + s d for a spread of s, or nb = -na + s d.
  const float steps[] = {0.0f, 1e-4f, 1e-3f, 0.01f, 0.05f, 0.2f, 0.5f, 1.0f, 2.0f, 4.0f};
  for (int k = 0; k < 200; ++k) {
    float na[3], d[3], nb[3];
    random_vector(rng, na);
    random_vector(rng, d);
    const float s = steps[k % 10];
    const bool opposite = k % 7 == 3;
    for (int c = 0; c < 3; ++c) nb[c] = (opposite ? -na[c] : na[c]) + s * d[c];
    spans.push_back(span_between(random_count(rng), na, nb));
  }
  // Long spans: adaptive's segments (>= 512 px) and bisection (>= 128 px), about 10 and 60 degrees.
  for (float s : {0.2f, 1.2f}) {
    float na[3], d[3], nb[3];
    random_vector(rng, na);
    random_vector(rng, d);
    for (int c = 0; c < 3; ++c) nb[c] = na[c] + s * d[c];
    spans.push_back(span_between(1100, na, nb));
  }
  // Magnitudes: the same directions scaled by 2^k, denormal to huge (exact scaling).
  for (int e = -140; e <= 120; e += 13) {
    float na[3], nb[3];
    random_vector(rng, na);
    random_vector(rng, nb);
    for (int c = 0; c < 3; ++c) {
      na[c] = std::ldexp(na[c], e);
      nb[c] = std::ldexp(nb[c], e);
    }
    spans.push_back(span_between(1 + rng.below(40), na, nb));
  }
  // A zero-length normal at pixel 3, and inputs that must shade ambient.
  Span through_zero;
  through_zero.count = 7;
  for (int c = 0; c < 3; ++c) {
    through_zero.dn[c] = 0.25f * static_cast<float>(c + 1);
    through_zero.n0[c] = -3.0f * through_zero.dn[c];
  }
  spans.push_back(through_zero);
  Span bad;
  bad.count = 5;
  bad.n0[1] = std::nanf("");
  spans.push_back(bad);
  bad.n0[1] = 0.0f;
  bad.dn[0] = INFINITY;
  spans.push_back(bad);
  return spans;
}

// ---- the configurations --------------------------------------------------------------------------------
struct Config {
  std::string name;
  Method method;
  float specular, exponent, tolerance;
  int lights;
  bool bitwise;  // exact-ieee with a diffuse or integer-exponent material: same bytes required
};

std::vector<Config> configs() {
  struct Material {
    const char* name;
    float specular, exponent;
  };
  const Material materials[] = {{"diffuse", 0.0f, 0.0f}, {"n1", 0.5f, 1.0f},     {"n8", 0.5f, 8.0f},
                                {"n32", 0.5f, 32.0f},    {"n128", 0.5f, 128.0f}, {"n4096", 0.5f, kMaxExponent},
                                {"n2.5", 0.5f, 2.5f}};
  std::vector<Config> out;
  for (int mi = 0; mi < kMethodCount; ++mi) {
    const auto m = static_cast<Method>(mi);
    for (const Material& mat : materials) {
      for (int lights : {1, 3}) {
        for (float tol : m == Method::adaptive ? std::vector<float>{0.5f, 2.0f} : std::vector<float>{0.5f}) {
          std::string name = std::string(method_name(m)) + "/" + mat.name + "/" + std::to_string(lights) + "light";
          if (m == Method::adaptive) name += "/tol" + std::to_string(tol).substr(0, 3);
          const bool integer = mat.exponent == std::floor(mat.exponent);
          out.push_back({name, m, mat.specular, mat.exponent, tol, lights, m == Method::exact_ieee && integer});
        }
      }
    }
  }
  return out;
}

ShadingSetup setup_of(const Config& c, Isa isa) {
  ShadingSetup s;
  s.method = c.method;
  s.isa = isa;
  s.tolerance_lsb = c.tolerance;
  s.material.ambient = 0.1f;
  s.material.diffuse = 0.8f;
  s.material.specular = c.specular;
  s.material.exponent = c.exponent;
  s.material.colour[0] = 1.0f;
  s.material.colour[1] = 0.8f;
  s.material.colour[2] = 0.55f;
  const float dirs[3][3] = {{0.3f, -0.4f, 0.87f}, {-0.7f, 0.2f, 0.5f}, {0.1f, 0.9f, 0.35f}};
  const float intensity[3] = {1.0f, 0.5f, 0.3f};
  s.light_count = c.lights;
  for (int l = 0; l < c.lights; ++l) {
    std::memcpy(s.lights[l].direction, dirs[l], sizeof dirs[l]);
    s.lights[l].intensity = c.lights == 1 ? 1.0f : intensity[l];
  }
  s.viewer.direction[0] = 0.1f;
  s.viewer.direction[2] = 1.0f;
  return s;
}

// ---- shading and the file --------------------------------------------------------------------------------
struct Block {
  std::string isa, config;
  std::vector<std::uint32_t> intensity_bits, rgba;
};

bool shade(const Config& c, Isa isa, const std::vector<Span>& spans, Block* out, std::string* error) {
  Shader shader;
  if (const Status s = prepare(setup_of(c, isa), &shader); s != Status::ok) {
    *error = c.name + " on " + isa_name(isa) + ": " + status_message(s);
    return false;
  }
  std::size_t total = 0;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    total += static_cast<std::size_t>(spans[k].count) * (k < kAloneSpans ? 2 : 1);
  }
  // Batched, then alone.
  std::vector<float> intensity(total);
  std::vector<std::uint32_t> rgba(total);
  std::vector<SpanJob> jobs;
  std::size_t at = 0;
  for (const Span& s : spans) {
    jobs.push_back({s, &intensity[at], &rgba[at]});
    at += static_cast<std::size_t>(s.count);
  }
  // Batches of 37: full setup batches of 16, partial ones, and batches that straddle span lengths.
  for (std::size_t first = 0; first < jobs.size(); first += 37) {
    const auto n = static_cast<std::int32_t>(std::min<std::size_t>(37, jobs.size() - first));
    if (const Status s = shade_spans(shader, &jobs[first], n); s != Status::ok) {
      *error = c.name + ": shade_spans: " + status_message(s);
      return false;
    }
  }
  for (std::size_t k = 0; k < kAloneSpans && k < spans.size(); ++k) {
    const Span& s = spans[k];
    if (const Status st = shade_span(shader, s, &intensity[at], &rgba[at]); st != Status::ok) {
      *error = c.name + ": shade_span: " + status_message(st);
      return false;
    }
    at += static_cast<std::size_t>(s.count);
  }
  out->isa = isa_name(isa);
  out->config = c.name;
  out->intensity_bits.resize(intensity.size());
  std::memcpy(out->intensity_bits.data(), intensity.data(), intensity.size() * sizeof(float));
  out->rgba = std::move(rgba);
  return true;
}

void put_u32(std::ofstream& f, std::uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
  f.write(reinterpret_cast<const char*>(b), 4);
}
void put_string(std::ofstream& f, const std::string& s) {
  put_u32(f, static_cast<std::uint32_t>(s.size()));
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
}

bool get_u32(std::ifstream& f, std::uint32_t* v) {
  unsigned char b[4];
  if (!f.read(reinterpret_cast<char*>(b), 4)) return false;
  *v = std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
  return true;
}
bool get_string(std::ifstream& f, std::string* s) {
  std::uint32_t n = 0;
  if (!get_u32(f, &n) || n > 4096) return false;
  s->resize(n);
  return static_cast<bool>(f.read(s->data(), n));
}

bool read_file(const char* path, std::vector<Block>* blocks, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  std::string magic(sizeof kMagic - 1, '\0');
  if (!f || !f.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kMagic) {
    *error = std::string(path) + ": not a spanshade_crossarch file";
    return false;
  }
  for (;;) {
    Block b;
    if (!get_string(f, &b.isa)) break;
    std::uint32_t n = 0;
    if (!get_string(f, &b.config) || !get_u32(f, &n) || n > (1u << 28)) {
      *error = std::string(path) + ": truncated block header";
      return false;
    }
    b.intensity_bits.resize(n);
    b.rgba.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!get_u32(f, &b.intensity_bits[i]) || !get_u32(f, &b.rgba[i])) {
        *error = std::string(path) + ": truncated block " + b.isa + " " + b.config;
        return false;
      }
    }
    blocks->push_back(std::move(b));
  }
  return true;
}

int write_mode(const char* path, const std::vector<std::string>& isa_names) {
  std::vector<Isa> isas;
  for (const std::string& name : isa_names) {
    Isa isa{};
    if (!isa_from_name(name.c_str(), &isa) || isa == Isa::best || !isa_supported(isa)) {
      std::fprintf(stderr, "spanshade_crossarch: --isa %s: not an ISA this build and CPU support\n", name.c_str());
      return 2;
    }
    isas.push_back(isa);
  }
  if (isas.empty()) {
    for (int i = 0; i < kIsaCount; ++i) {
      if (isa_supported(static_cast<Isa>(i))) isas.push_back(static_cast<Isa>(i));
    }
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "spanshade_crossarch: cannot write %s\n", path);
    return 2;
  }
  f.write(kMagic, sizeof kMagic - 1);
  const std::vector<Span> spans = span_set();
  std::size_t pixels = 0;
  for (Isa isa : isas) {
    for (const Config& c : configs()) {
      Block b;
      std::string error;
      if (!shade(c, isa, spans, &b, &error)) {
        std::fprintf(stderr, "spanshade_crossarch: %s\n", error.c_str());
        return 2;
      }
      put_string(f, b.isa);
      put_string(f, b.config);
      put_u32(f, static_cast<std::uint32_t>(b.rgba.size()));
      for (std::size_t i = 0; i < b.rgba.size(); ++i) {
        put_u32(f, b.intensity_bits[i]);
        put_u32(f, b.rgba[i]);
      }
      pixels += b.rgba.size();
    }
  }
  if (!f.flush()) {
    std::fprintf(stderr, "spanshade_crossarch: writing %s failed\n", path);
    return 2;
  }
  std::printf("spanshade_crossarch: %zu spans x %zu configurations x %zu ISAs (", spans.size(), configs().size(),
              isas.size());
  for (std::size_t i = 0; i < isas.size(); ++i) std::printf("%s%s", i ? " " : "", isa_name(isas[i]));
  std::printf("): %zu pixels written to %s\n", pixels, path);
  return 0;
}

// One span through shade_span(), into buffers of a fixed size whatever the count: the per-pixel instructions
// executed are then the kernel's alone.
int probe_mode(const std::string& isa_name_arg, const std::string& method_arg, const std::string& material, int count) {
  constexpr int kMaxProbe = 1 << 14;
  Isa isa{};
  Method method{};
  if (!isa_from_name(isa_name_arg.c_str(), &isa) || !method_from_name(method_arg.c_str(), &method) ||
      (material != "diffuse" && material != "specular") || count < 1 || count > kMaxProbe) {
    std::fprintf(stderr, "spanshade_crossarch probe: bad --isa, --method, --material or --count\n");
    return 2;
  }
  Config c{"probe", method, material == "specular" ? 0.5f : 0.0f, 32.0f, 0.5f, 1, false};
  Shader shader;
  if (const Status st = prepare(setup_of(c, isa), &shader); st != Status::ok) {
    std::fprintf(stderr, "spanshade_crossarch probe: %s\n", status_message(st));
    return 2;
  }
  static float intensity[kMaxProbe];
  static std::uint32_t rgba[kMaxProbe];
  // 5 degrees between the end normals, near the light: lit, every method on its ordinary path.
  const float na[3] = {0.30f, -0.30f, 0.9055385f}, nb[3] = {0.38f, -0.31f, 0.8717798f};
  const Status st = shade_span(shader, span_between(count, na, nb), intensity, rgba);
  if (st != Status::ok) {
    std::fprintf(stderr, "spanshade_crossarch probe: %s\n", status_message(st));
    return 2;
  }
  std::printf("%s %s %s %d px: pixel 0 %.6f\n", isa_name(isa), method_name(method), material.c_str(), count,
              double(intensity[0]));
  return 0;
}

int channel_diff(std::uint32_t a, std::uint32_t b) {
  int worst = 0;
  for (int ch = 0; ch < 4; ++ch) {
    const int d = std::abs(static_cast<int>((a >> (8 * ch)) & 0xFFu) - static_cast<int>((b >> (8 * ch)) & 0xFFu));
    worst = std::max(worst, d);
  }
  return worst;
}

// Every configuration on every ISA a file holds (a file cut short or written for part of the set compares
// less than it seems to), and the ISAs the caller requires. Returns false after printing what is missing.
bool complete(const char* path, const std::vector<Block>& blocks, const std::vector<Config>& all,
              const std::vector<std::string>& required_isas) {
  std::map<std::string, std::set<std::string>> configs_by_isa;
  for (const Block& x : blocks) configs_by_isa[x.isa].insert(x.config);
  bool ok = true;
  for (const std::string& isa : required_isas) {
    if (configs_by_isa.count(isa) == 0) {
      std::fprintf(stderr, "spanshade_crossarch: %s holds no %s blocks\n", path, isa.c_str());
      ok = false;
    }
  }
  for (const auto& [isa, names] : configs_by_isa) {
    for (const Config& c : all) {
      if (names.count(c.name) == 0) {
        std::fprintf(stderr, "spanshade_crossarch: %s: %s has no %s block\n", path, isa.c_str(), c.name.c_str());
        ok = false;
      }
    }
  }
  return ok;
}

int compare_mode(const char* path_a, const char* path_b, const std::vector<std::string>& required_isas) {
  std::vector<Block> a, b;
  std::string error;
  if (!read_file(path_a, &a, &error) || !read_file(path_b, &b, &error)) {
    std::fprintf(stderr, "spanshade_crossarch: %s\n", error.c_str());
    return 2;
  }
  std::map<std::string, const Config*> by_name;
  const std::vector<Config> all = configs();
  if (!complete(path_a, a, all, {}) || !complete(path_b, b, all, required_isas)) return 1;
  for (const Config& c : all) by_name[c.name] = &c;
  std::map<std::string, std::vector<const Block*>> a_by_config;
  for (const Block& x : a) a_by_config[x.config].push_back(&x);
  // Per method: pairs compared, pixels, pixels whose bytes differ, worst rgba channel difference.
  struct Tally {
    long pairs = 0, pixels = 0, differing = 0;
    int worst = 0;
  };
  std::map<std::string, Tally> tally;  // method/bitwise-or-not
  int violations = 0;
  long compared = 0;
  for (const Block& y : b) {
    const auto cfg = by_name.find(y.config);
    const auto xs = a_by_config.find(y.config);
    if (cfg == by_name.end() || xs == a_by_config.end()) {
      std::fprintf(stderr, "spanshade_crossarch: %s: configuration %s not in %s\n", path_b, y.config.c_str(), path_a);
      return 2;
    }
    const Config& c = *cfg->second;
    const std::string key = std::string(method_name(c.method)) + (c.bitwise ? " (diffuse, integer n)" : "");
    for (const Block* x : xs->second) {
      if (x->rgba.size() != y.rgba.size()) {
        std::fprintf(stderr, "spanshade_crossarch: %s: %zu vs %zu pixels (different span sets)\n", y.config.c_str(),
                     x->rgba.size(), y.rgba.size());
        return 2;
      }
      Tally& t = tally[key];
      ++t.pairs;
      int reported = 0;
      for (std::size_t i = 0; i < y.rgba.size(); ++i) {
        const bool same = x->intensity_bits[i] == y.intensity_bits[i] && x->rgba[i] == y.rgba[i];
        const int d = channel_diff(x->rgba[i], y.rgba[i]);
        ++t.pixels;
        t.differing += same ? 0 : 1;
        t.worst = std::max(t.worst, d);
        const int allowed = c.method == Method::adaptive && c.tolerance > 0.5f ? int(2.0f * c.tolerance) + 1 : 1;
        const bool bad = c.bitwise ? !same : d > allowed;
        if (bad) {
          ++violations;
          if (reported++ < 3) {
            float fx, fy;
            std::memcpy(&fx, &x->intensity_bits[i], sizeof fx);
            std::memcpy(&fy, &y.intensity_bits[i], sizeof fy);
            std::printf("VIOLATION %s: %s %.9g %08x vs %s %.9g %08x at pixel %zu (%s)\n", y.config.c_str(),
                        y.isa.c_str(), double(fy), unsigned(y.rgba[i]), x->isa.c_str(), double(fx),
                        unsigned(x->rgba[i]), i, c.bitwise ? "must be the same bytes" : "beyond the cross-ISA bound");
          }
        }
      }
      ++compared;
    }
  }
  std::printf("%-34s %6s %10s %12s %s\n", "method", "pairs", "pixels", "not-same", "worst rgba diff (LSB)");
  for (const auto& [key, t] : tally) {
    std::printf("%-34s %6ld %10ld %12ld %d\n", key.c_str(), t.pairs, t.pixels, t.differing, t.worst);
  }
  std::printf("spanshade_crossarch: %ld ISA pairs compared (%s against %s): %d violations\n", compared, path_b, path_a,
              violations);
  return violations == 0 && compared > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "write" && argc >= 3) {
    std::vector<std::string> isas;
    for (int i = 3; i < argc; ++i) {
      if (std::strcmp(argv[i], "--isa") == 0 && i + 1 < argc) {
        isas.push_back(argv[++i]);
      } else {
        std::fprintf(stderr, "spanshade_crossarch: unknown argument %s\n", argv[i]);
        return 2;
      }
    }
    return write_mode(argv[2], isas);
  }
  if (mode == "compare" && (argc == 4 || (argc == 6 && std::strcmp(argv[4], "--require-isas") == 0))) {
    std::vector<std::string> required;
    if (argc == 6) {
      std::string list = argv[5];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        if (comma > at) required.push_back(list.substr(at, comma - at));
        at = comma + 1;
      }
    }
    return compare_mode(argv[2], argv[3], required);
  }
  if (mode == "probe" && argc == 10) {
    std::map<std::string, std::string> opt;
    for (int i = 2; i + 1 < argc; i += 2) opt[argv[i]] = argv[i + 1];
    if (opt.count("--isa") && opt.count("--method") && opt.count("--material") && opt.count("--count")) {
      return probe_mode(opt["--isa"], opt["--method"], opt["--material"], std::atoi(opt["--count"].c_str()));
    }
  }
  std::fprintf(stderr,
               "usage: spanshade_crossarch write FILE [--isa I]...\n"
               "       spanshade_crossarch compare A B [--require-isas I,J]   (every ISA of B against every ISA of A)\n"
               "       spanshade_crossarch probe --isa I --method M --material diffuse|specular --count N\n");
  return 2;
}
