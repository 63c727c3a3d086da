// spanshade stability: the stiff and extreme input families (tools/stability/families.*) shaded by every
// method, max error against float64 standard Phong and a NaN / [0, 1] check (table 1); and the float32
// drift of the sphere-angle recurrence and of the linear normal against span length (table 2,
// tools/stability/drift.*), beside the independent check's figures docs/MATH.md §7.3-§7.4 quotes, where the sweeps
// overlap; and every method's max error by the decade of the normals' magnitude and by the pixels' condition
// number (tables 3 and 4, tools/stability/sweeps.*); and the hostile positional inputs (point lights and a local
// viewer: a light on the surface, behind it, 1/w crossing or tending to 0, positions scaled by 2^+-60, the viewer
// on the surface) for every method that shades them (table 5, positional_hostile.*).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "common.hpp"
#include "drift.hpp"
#include "families.hpp"
#include "json_writer.hpp"
#include "positional_hostile.hpp"
#include "reference.hpp"
#include "sweeps.hpp"

namespace spanshade::cli {
namespace {

constexpr const char* kName = "stability";

// The independent check's measurements quoted in docs/MATH.md §7.3-§7.4, printed in columns labelled
// "MATH.md" beside ours (never as ours).
struct MathRecurrence {
  int l;
  double psi_deg, naive_rad, stable_rad;  // docs/MATH.md §7.4's table
};
constexpr MathRecurrence kMathRecurrence[] = {
    {512, 10, 2.5e-3, 4.5e-7}, {4096, 60, 0.81, 9.3e-7}, {8192, 60, 0.24, 9.2e-7}, {8192, 1, 4.6e-5, 5.0e-5}};
struct MathLinear {
  int s;  // px per segment; docs/MATH.md §7.3's table states no psi
  double direct, repeated;
};
constexpr MathLinear kMathLinear[] = {{64, 3.1e-8, 1.3e-6}, {1024, 3.4e-8, 3.1e-5}, {8192, 3.4e-8, 1.6e-4}};

const MathRecurrence* math_recurrence(int l, double psi) {
  for (const auto& m : kMathRecurrence) {
    if (m.l == l && m.psi_deg == psi) return &m;
  }
  return nullptr;
}
const MathLinear* math_linear(int l) {
  for (const auto& m : kMathLinear) {
    if (m.s == l) return &m;
  }
  return nullptr;
}

struct Cell {
  double max_lsb = 0.0;
  long long pixels = 0;
  long long bad = 0;  // NaN or outside [0, 1]
};

struct FamilyResult {
  const stability::Family* family;
  std::vector<Cell> cells;  // one per shading method
};

FamilyResult measure(const stability::Family& fam, Isa isa) {
  FamilyResult r{&fam, std::vector<Cell>(kShadingMethodCount)};
  std::vector<float> out;
  std::vector<double> ref;
  for (const stability::Case& c : fam.cases) {
    const reference::Lighting lit = reference::lighting_from(c.setup);
    const auto n = static_cast<std::size_t>(c.span.count);
    ref.assign(n, 0.0);
    if (fam.ambient_reference) {
      std::fill(ref.begin(), ref.end(), reference::shade_unit(lit, glm::dvec3(0.0)));
    } else {
      reference::phong_span(lit, c.span, ref.data());
    }
    for (int mi = 0; mi < kShadingMethodCount; ++mi) {
      ShadingSetup s = c.setup;
      s.method = static_cast<Method>(mi);
      s.isa = isa;
      Shader shader;
      Cell& cell = r.cells[static_cast<std::size_t>(mi)];
      // A setup the library refuses, or a span it refuses, counts as a violation: every case here is valid.
      // NaN-filled, so that a pixel the kernel leaves unwritten counts as a violation too.
      out.assign(n, std::numeric_limits<float>::quiet_NaN());
      if (prepare(s, &shader) != Status::ok || shade_span(shader, c.span, out.data(), nullptr) != Status::ok) {
        cell.bad += std::max<long long>(1, c.span.count);
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const float v = out[i];
        if (!(v >= 0.0f && v <= 1.0f)) {
          ++cell.bad;
          continue;
        }
        cell.max_lsb = std::max(cell.max_lsb, 255.0 * std::abs(double(v) - ref[i]));
      }
      cell.pixels += c.span.count;
    }
  }
  return r;
}

// Table 5: one cell per hostile family and positional method.
struct HostileCell {
  double max_lsb = 0.0, bound_lsb = -1.0;  // bound: negative where the family or method has none
  long long pixels = 0, skipped = 0, bad = 0, over_bound = 0;
};
struct HostileResult {
  const HostileFamily* family;
  std::vector<HostileCell> cells;  // one per kHostileMethods
};

HostileResult measure_hostile(const HostileFamily& fam, Isa isa) {
  constexpr std::size_t kMethods = sizeof kHostileMethods / sizeof kHostileMethods[0];
  HostileResult r{&fam, std::vector<HostileCell>(kMethods)};
  std::vector<float> out;
  for (const HostileCase& c : fam.cases) {
    const reference::Lighting lit = reference::lighting_from(c.setup);
    const auto n = static_cast<std::size_t>(c.span.count);
    for (std::size_t mi = 0; mi < kMethods; ++mi) {
      ShadingSetup s = c.setup;
      s.method = kHostileMethods[mi];
      s.isa = isa;
      HostileCell& cell = r.cells[mi];
      const double bound = fam.bounded ? hostile_bound_lsb(s.method, s) : -1.0;
      cell.bound_lsb = bound;
      Shader shader;
      out.assign(n, std::numeric_limits<float>::quiet_NaN());
      if (prepare(s, &shader) != Status::ok || shade_span(shader, c.span, out.data(), nullptr) != Status::ok) {
        cell.bad += std::max<long long>(1, c.span.count);
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const float v = out[i];
        if (!(v >= 0.0f && v <= 1.0f)) {
          ++cell.bad;
          continue;
        }
        if (skipped_pixel(c.span, static_cast<int>(i))) {
          ++cell.skipped;
          continue;
        }
        const double err = 255.0 * std::abs(double(v) - reference::phong_pixel(lit, c.span, static_cast<int>(i)));
        cell.max_lsb = std::max(cell.max_lsb, err);
        if (bound >= 0.0 && err > bound) ++cell.over_bound;
      }
      cell.pixels += c.span.count;
    }
  }
  return r;
}

void print_table5(const std::vector<HostileResult>& results, Isa isa) {
  std::printf(
      "\nTable 5: point lights and a local viewer on hostile geometry, max error (LSB) against float64 "
      "standard Phong, isa %s, adaptive at 0.5 LSB\n(bounded families: exact methods <= %.3g LSB, adaptive <= "
      "its tolerance; pixels with 1/w within float rounding of 0 skipped)\n\n",
      isa_name(isa), 2e-5 * 255.0);
  std::printf("%-42s %7s", "family", "pixels");
  for (Method m : kHostileMethods) std::printf(" %11s", method_name(m));
  std::printf(" %7s %5s %5s\n", "bounded", "over", "bad");
  for (const HostileResult& r : results) {
    long long bad = 0, over = 0;
    std::printf("%-42s %7lld", r.family->name.c_str(), r.cells[0].pixels);
    for (const HostileCell& c : r.cells) {
      std::printf(" %11.4g", c.max_lsb);
      bad += c.bad;
      over += c.over_bound;
    }
    std::printf(" %7s %5lld %5lld%s\n", r.family->bounded ? "yes" : "no", over, bad,
                bad + over ? "  <-- VIOLATION" : "");
  }
  std::printf("\nDocumented behaviour per family:\n");
  for (const HostileResult& r : results)
    std::printf("  %-42s %s\n", r.family->name.c_str(), r.family->behaviour.c_str());
}

struct DriftRow {
  int l;
  double psi_deg;
  stability::RecurrenceDrift rec;
  stability::LinearDrift lin;
};

void print_table1(const std::vector<FamilyResult>& results, Isa isa) {
  std::printf(
      "Table 1: max error (LSB = 1/255) against float64 standard Phong, isa %s, adaptive at 0.5 LSB unless the "
      "family sets it\n\n",
      isa_name(isa));
  std::printf("%-48s %7s", "family", "pixels");
  for (int mi = 0; mi < kShadingMethodCount; ++mi) std::printf(" %11s", method_name(static_cast<Method>(mi)));
  std::printf(" %5s\n", "bad");
  long long total_bad = 0;
  for (const FamilyResult& r : results) {
    long long bad = 0;
    std::printf("%-48s %7lld", (r.family->name + (r.family->ambient_reference ? " *" : "")).c_str(), r.cells[0].pixels);
    for (const Cell& c : r.cells) {
      std::printf(" %11.4g", c.max_lsb);
      bad += c.bad;
    }
    std::printf(" %5lld\n", bad);
    total_bad += bad;
  }
  std::printf("\n* reference: ambient only (the documented result for non-finite inputs)\n");
  std::printf("bad: pixels that were NaN or outside [0, 1] (or a refused setup/span), over all methods: %lld%s\n",
              total_bad, total_bad ? "  <-- VIOLATION" : "");
  std::printf("\nDocumented behaviour per family:\n");
  for (const FamilyResult& r : results)
    std::printf("  %-48s %s\n", r.family->name.c_str(), r.family->behaviour.c_str());
}

void print_table2(const std::vector<DriftRow>& rows, int trials) {
  std::printf(
      "\nTable 2a: sphere-angle recurrence (kernel/src/chebyshev.inl, compiled with the CLI's flags), pixels "
      "p = 0..l, phi = psi / l,\nmax angle (rad) and max ||N| - 1| against float64 slerp, %d random arc "
      "planes;\nMATH.md columns: the independent check quoted in docs/MATH.md section 7.4 (its own run, written for "
      "the recurrence on the 3D "
      "normal; chebyshev.inl runs it on the coefficient pair (c, s))\n\n",
      trials);
  std::printf("%6s %5s %11s %11s %11s %11s %11s %11s\n", "l", "psi", "naive", "MATH.md", "stable", "MATH.md",
              "naive |N|-1", "stable |N|-1");
  for (const DriftRow& r : rows) {
    const MathRecurrence* m = math_recurrence(r.l, r.psi_deg);
    char naive_ref[32] = "", stable_ref[32] = "";
    if (m) {
      std::snprintf(naive_ref, sizeof naive_ref, "%.2g", m->naive_rad);
      std::snprintf(stable_ref, sizeof stable_ref, "%.2g", m->stable_rad);
    }
    std::printf("%6d %5g %11.3g %11s %11.3g %11s %11.3g %11.3g\n", r.l, r.psi_deg, r.rec.naive_angle_rad, naive_ref,
                r.rec.stable_angle_rad, stable_ref, r.rec.naive_length_err, r.rec.stable_length_err);
  }
  std::printf(
      "\nTable 2b: linear normal, dN = (Nb - Na) / l in float32, pixels i = 0..l, max component error against "
      "the float64 lerp of the same float32 inputs;\nMATH.md columns: docs/MATH.md section 7.3 at S = l px per segment "
      "(its own run; it states no psi)\n\n");
  std::printf("%6s %5s %11s %11s %11s %11s\n", "l", "psi", "N += dN", "MATH.md", "N0 + i dN", "MATH.md");
  for (const DriftRow& r : rows) {
    const MathLinear* m = math_linear(r.l);
    char acc_ref[32] = "", dir_ref[32] = "";
    if (m) {
      std::snprintf(acc_ref, sizeof acc_ref, "%.2g", m->repeated);
      std::snprintf(dir_ref, sizeof dir_ref, "%.2g", m->direct);
    }
    std::printf("%6d %5g %11.3g %11s %11.3g %11s\n", r.l, r.psi_deg, r.lin.accumulate_err, acc_ref, r.lin.direct_err,
                dir_ref);
  }
}

// Tables 3 and 4: one row per decade, one column per shading method.
void print_sweep(const char* title, const char* row_label, const std::vector<stability::SweepRow>& rows, bool kappa) {
  std::printf("\n%s\n\n%-10s %8s", title, row_label, "pixels");
  for (int mi = 0; mi < kShadingMethodCount; ++mi) std::printf(" %11s", method_name(static_cast<Method>(mi)));
  std::printf(" %5s\n", "bad");
  for (const stability::SweepRow& r : rows) {
    char label[32];
    if (kappa) {
      std::snprintf(label, sizeof label, r.decade == stability::kKappaDecades - 1 ? ">= 1e%d" : "1e%d", r.decade);
    } else {
      std::snprintf(label, sizeof label, "1e%d", r.decade);
    }
    long long bad = 0;
    std::printf("%-10s %8lld", label, r.cells[0].pixels);
    for (const stability::SweepCell& c : r.cells) {
      if (c.pixels == 0) {
        std::printf(" %11s", "-");
      } else {
        std::printf(" %11.4g", c.max_lsb);
      }
      bad += c.bad;
    }
    std::printf(" %5lld\n", bad);
  }
}

void write_sweep(bench::JsonWriter& w, const char* key, const char* field,
                 const std::vector<stability::SweepRow>& rows) {
  w.key(key);
  w.begin_array();
  for (const stability::SweepRow& r : rows) {
    for (int mi = 0; mi < kShadingMethodCount; ++mi) {
      const stability::SweepCell& c = r.cells[static_cast<std::size_t>(mi)];
      w.begin_object();
      w.key(field);
      w.value(r.decade);
      w.key("method");
      w.value(method_name(static_cast<Method>(mi)));
      w.key("max_err_lsb");
      w.value(c.max_lsb);
      w.key("pixels");
      w.value(c.pixels);
      w.key("nan_or_out_of_range");
      w.value(c.bad);
      w.end_object();
    }
  }
  w.end_array();
}

// Every table as records; the MATH.md figures as separate, labelled fields (null where they do not overlap).
void write_json(std::FILE* f, Isa isa, bool quick, int trials, const std::vector<FamilyResult>& results,
                const std::vector<DriftRow>& rows, const std::vector<stability::SweepRow>& magnitude,
                const std::vector<stability::SweepRow>& conditioning, const std::vector<HostileResult>& hostile) {
  bench::JsonWriter w(f);
  auto num_or_null = [&w](const double* v) { v ? w.value(*v) : w.null(); };
  w.begin_object();
  w.key("tool");
  w.value("spanshade stability");
  w.key("isa");
  w.value(isa_name(isa));
  w.key("quick");
  w.value(quick);
  w.key("methods");
  w.begin_array();
  for (int mi = 0; mi < kShadingMethodCount; ++mi) w.value(method_name(static_cast<Method>(mi)));
  w.end_array();
  w.key("families");
  w.begin_array();
  for (const FamilyResult& r : results) {
    w.begin_object();
    w.key("name");
    w.value(r.family->name);
    w.key("behaviour");
    w.value(r.family->behaviour);
    w.key("reference");
    w.value(r.family->ambient_reference ? "ambient" : "phong");
    w.key("cases");
    w.value(static_cast<long long>(r.family->cases.size()));
    w.end_object();
  }
  w.end_array();
  w.key("max_error");
  w.begin_array();
  for (const FamilyResult& r : results) {
    for (int mi = 0; mi < kShadingMethodCount; ++mi) {
      const Cell& c = r.cells[static_cast<std::size_t>(mi)];
      w.begin_object();
      w.key("family");
      w.value(r.family->name);
      w.key("method");
      w.value(method_name(static_cast<Method>(mi)));
      w.key("max_err_lsb");
      w.value(c.max_lsb);
      w.key("pixels");
      w.value(c.pixels);
      w.key("nan_or_out_of_range");
      w.value(c.bad);
      w.end_object();
    }
  }
  w.end_array();
  w.key("drift_trials");
  w.value(trials);
  w.key("recurrence_drift");
  w.begin_array();
  for (const DriftRow& r : rows) {
    const MathRecurrence* m = math_recurrence(r.l, r.psi_deg);
    for (const bool naive : {true, false}) {
      w.begin_object();
      w.key("length");
      w.value(r.l);
      w.key("psi_deg");
      w.value(r.psi_deg);
      w.key("form");
      w.value(naive ? "naive" : "stable");
      w.key("max_angle_rad");
      w.value(naive ? r.rec.naive_angle_rad : r.rec.stable_angle_rad);
      w.key("max_length_err");
      w.value(naive ? r.rec.naive_length_err : r.rec.stable_length_err);
      w.key("math_md_angle_rad");
      num_or_null(m ? (naive ? &m->naive_rad : &m->stable_rad) : nullptr);
      w.end_object();
    }
  }
  w.end_array();
  w.key("linear_drift");
  w.begin_array();
  for (const DriftRow& r : rows) {
    const MathLinear* m = math_linear(r.l);
    for (const bool acc : {true, false}) {
      w.begin_object();
      w.key("length");
      w.value(r.l);
      w.key("psi_deg");
      w.value(r.psi_deg);
      w.key("form");
      w.value(acc ? "accumulate" : "direct");
      w.key("max_component_err");
      w.value(acc ? r.lin.accumulate_err : r.lin.direct_err);
      w.key("math_md");
      num_or_null(m ? (acc ? &m->repeated : &m->direct) : nullptr);
      w.end_object();
    }
  }
  w.end_array();
  write_sweep(w, "by_magnitude", "decade", magnitude);
  write_sweep(w, "by_conditioning", "kappa_decade", conditioning);
  w.key("positional");
  w.begin_array();
  for (const HostileResult& r : hostile) {
    for (std::size_t mi = 0; mi < r.cells.size(); ++mi) {
      const HostileCell& c = r.cells[mi];
      w.begin_object();
      w.key("family");
      w.value(r.family->name);
      w.key("behaviour");
      w.value(r.family->behaviour);
      w.key("method");
      w.value(method_name(kHostileMethods[mi]));
      w.key("max_err_lsb");
      w.value(c.max_lsb);
      w.key("bound_lsb");
      c.bound_lsb >= 0.0 ? w.value(c.bound_lsb) : w.null();
      w.key("pixels");
      w.value(c.pixels);
      w.key("skipped_pixels");
      w.value(c.skipped);
      w.key("over_bound");
      w.value(c.over_bound);
      w.key("nan_or_out_of_range");
      w.value(c.bad);
      w.end_object();
    }
  }
  w.end_array();
  w.end_object();
}

int run(const Args& args) {
  const Options opt(args);
  if (opt.has("--help")) {
    std::printf(
        "usage: spanshade stability [--isa I] [--quick] [--json FILE]\n"
        "  table 1: every method's max error (LSB) against float64 standard Phong on the stiff and extreme input\n"
        "           families, and a count of NaN / out-of-[0, 1] outputs (there should be none);\n"
        "  table 2: float32 drift against span length of the sphere-angle recurrence (naive and stable form,\n"
        "           against float64 slerp) and of the linear normal (N += dN and N0 + i dN, against float64 lerp);\n"
        "  table 3: every method's max error (LSB) by the decade of the normals' magnitude, 1e-45 .. 1e38;\n"
        "  table 4: every method's max error (LSB) by the decade of the pixel's condition number\n"
        "           kappa = (|n0| + i |dn|) / |P_i|, 1 .. >= 1e7;\n"
        "  table 5: point lights and a local viewer on hostile geometry (a light on the surface, behind it, 1/w\n"
        "           crossing or tending to 0, positions x 2^+-60, the viewer on the surface), every positional "
        "method.\n"
        "  --isa I      scalar sse41 avx2 avx512 best (table 1; default best)\n"
        "  --quick      a smaller sweep (CI)\n"
        "  --json FILE  both tables as records\n");
    return 0;
  }
  if (const std::string bad = opt.unknown({"--isa", "--quick", "--json", "--help"}); !bad.empty()) {
    return fail(kName, "unknown option '" + bad + "' (see spanshade stability --help)");
  }
  for (const char* flag : {"--isa", "--json"}) {
    if (opt.has(flag) && !opt.value(flag)) return fail(kName, std::string(flag) + " needs a value");
  }
  Isa isa = Isa::best;
  std::string error;
  if (opt.value("--isa") ? !parse_isa(*opt.value("--isa"), &isa, &error) : !check_isa(isa, &error)) {
    return fail(kName, error);
  }
  if (isa == Isa::best) isa = default_isa();
  const bool quick = opt.has("--quick");

  std::FILE* json = nullptr;
  if (opt.value("--json")) {
    json = std::fopen(opt.value("--json")->c_str(), "w");
    if (!json) return fail(kName, "cannot write '" + *opt.value("--json") + "'");
  }

  const std::vector<stability::Family> families = stability::build_families(quick);
  std::vector<FamilyResult> results;
  long long violations = 0;
  for (const auto& fam : families) {
    results.push_back(measure(fam, isa));
    for (const Cell& c : results.back().cells) violations += c.bad;
  }
  print_table1(results, isa);

  const int trials = quick ? 2 : 8;
  std::vector<int> lengths = {16, 64, 256, 1024, 4096, 8192, 65535};
  if (!quick) lengths.insert(lengths.begin() + 3, 512);  // docs/MATH.md §7.4's l = 512 row
  std::vector<DriftRow> rows;
  for (int l : lengths) {
    for (double psi : {1.0, 10.0, 60.0}) {
      rows.push_back({l, psi, stability::recurrence_drift(l, psi, trials), stability::linear_drift(l, psi, trials)});
    }
  }
  print_table2(rows, trials);

  const std::vector<stability::SweepRow> magnitude = stability::magnitude_sweep(isa, quick);
  const std::vector<stability::SweepRow> conditioning = stability::conditioning_sweep(isa, quick);
  print_sweep(
      "Table 3: max error (LSB) against float64 standard Phong by the decade of the span's largest normal "
      "component (benign spans, psi <= 60 deg, 1-300 px; adaptive at 0.5 LSB)",
      "magnitude", magnitude, false);
  print_sweep(
      "Table 4: max error (LSB) against float64 standard Phong by the decade of the pixel's condition number "
      "kappa = (|n0| + i |dn|) / |P_i| (spans ending, starting or passing near zero, and benign ones)",
      "kappa", conditioning, true);
  std::vector<HostileResult> hostile;
  const std::vector<HostileFamily> hostile_fams = hostile_families(quick);
  for (const HostileFamily& fam : hostile_fams) {
    hostile.push_back(measure_hostile(fam, isa));
    for (const HostileCell& c : hostile.back().cells) violations += c.bad + c.over_bound;
  }
  print_table5(hostile, isa);
  for (const auto* sweep : {&magnitude, &conditioning}) {
    for (const stability::SweepRow& r : *sweep) {
      for (const stability::SweepCell& c : r.cells) violations += c.bad;
    }
  }

  if (json) {
    write_json(json, isa, quick, trials, results, rows, magnitude, conditioning, hostile);
    const bool ok = std::fclose(json) == 0;
    if (!ok) return fail(kName, "error writing '" + *opt.value("--json") + "'");
  }
  return violations == 0 ? 0 : 1;
}

const Register reg{
    {kName, "max error on stiff/extreme inputs; float32 drift of recurrences against span length", &run}};

}  // namespace
}  // namespace spanshade::cli
