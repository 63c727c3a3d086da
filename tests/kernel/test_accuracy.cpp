// Every method against the float64 references (kernel/reference) over seeded random spans, once per ISA:
// lengths 0-2048, psi 0-179 deg, unit, edge-interpolated and arbitrarily scaled ends, diffuse only and
// specular n = 1, 8, 32, 128. Each pixel's error must lie within the bound derived for its method
// (tests/support/bounds.hpp, docs/MATH.md §6), computed from the span; the worst error/bound ratio is printed.
#include <cstdio>
#include <map>

#include <shader_state.hpp>

#include "bounds.hpp"
#include "support.hpp"

namespace spanshade::test {
namespace {

constexpr double kExponents[] = {-1.0, 1.0, 8.0, 32.0, 128.0};  // -1: diffuse only
constexpr float kTolerances[] = {0.0f, 0.25f, 0.5f, 1.0f, 2.0f};

std::string material_name(double n) { return n < 0.0 ? "diffuse" : "n=" + std::to_string(int(n)); }

// Compares every pixel with the reference; on failure prints ISA, method, pixel and both values (first 3).
template <class BoundFn>
void check_pixels(const std::string& label, const Shaded& got, const std::vector<double>& ref, BoundFn&& bound,
                  Tally& tally, const std::string& key) {
  double worst_err = 0.0, worst_bound = 1.0, worst_ratio = -1.0;
  int failures = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double err = std::fabs(double(got.intensity[i]) - ref[i]);
    const double b = bound(int(i));
    if (!(err <= b) && failures++ < 3) {
      ADD_FAILURE() << label << ", pixel " << i << " of " << ref.size() << ": got " << got.intensity[i]
                    << ", reference " << ref[i] << ", |diff| " << err << " > bound " << b;
    }
    if (b > 0.0 && err / b > worst_ratio) {
      worst_ratio = err / b;
      worst_err = err;
      worst_bound = b;
    }
  }
  if (!ref.empty()) tally.add(key, worst_err, worst_bound);
}

struct Case {
  SpanCase sc;
  ShadingSetup setup;
  reference::Lighting lit;
  Terms terms;
  std::vector<double> phong, slerp;
  std::string label;  // span description for failure messages
};

Case make_case(std::mt19937& rng, double exponent, Isa isa) {
  Case c;
  c.sc = random_span(rng);
  c.setup = random_setup(rng, c.sc.span, exponent, Method::exact, isa);
  c.lit = reference::lighting_from(c.setup);
  c.terms = terms_of(c.lit);
  c.phong.resize(std::size_t(c.sc.span.count));
  c.slerp.resize(std::size_t(c.sc.span.count));
  reference::phong_span(c.lit, c.sc.span, c.phong.data());
  reference::slerp_span(c.lit, c.sc.span, c.slerp.data());
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s, count %d, psi %.4g deg, %s ends, %d light(s)", material_name(exponent).c_str(),
                c.sc.span.count, c.sc.psi_deg, c.sc.unit_ends ? "unit" : "non-unit", c.setup.light_count);
  c.label = buf;
  return c;
}

Shaded shade_with(const Case& c, Method m, Isa isa, int offset, float tolerance = 0.5f) {
  ShadingSetup s = c.setup;
  s.method = m;
  s.tolerance_lsb = tolerance;
  const Shader shader = must_prepare(s);
  const Shaded out = shade_checked(shader, c.sc.span, offset, label_of(isa, m, c.label));
  EXPECT_TRUE(outputs_sane(out, s)) << label_of(isa, m, c.label);
  return out;
}

class Accuracy : public IsaTest {};

// exact-naive, exact, exact-ieee: float32 rounding only (bounds.hpp exact_bound: about 1.2e-6 diffuse for
// well-conditioned spans, n times that on the specular term, growing with the span's condition number).
TEST_P(Accuracy, ExactMethodsWithinFloatRounding) {
  std::mt19937 rng(1001);
  Tally tally;
  for (double n : kExponents) {
    for (int k = 0; k < scaled(48); ++k) {
      const Case c = make_case(rng, n, isa());
      for (Method m : {Method::exact_naive, Method::exact, Method::exact_ieee}) {
        const Shaded out = shade_with(c, m, isa(), k % 16);
        check_pixels(
            label_of(isa(), m, c.label), out, c.phong, [&](int i) { return exact_bound(m, c.terms, c.sc.span, i); },
            tally, std::string(method_name(m)) + " " + material_name(n));
      }
    }
  }
  tally.print(isa());
}

// lyon: length error of the 3-term series (docs/MATH.md §5.6) plus float rounding.
TEST_P(Accuracy, LyonWithinSeriesLengthError) {
  std::mt19937 rng(1002);
  Tally tally;
  for (double n : kExponents) {
    for (int k = 0; k < scaled(48); ++k) {
      const Case c = make_case(rng, n, isa());
      const Shaded out = shade_with(c, Method::lyon, isa(), k % 16);
      check_pixels(
          label_of(isa(), Method::lyon, c.label), out, c.phong,
          [&](int i) { return lyon_bound(c.terms, c.sc.span, i); }, tally, "lyon " + material_name(n));
    }
  }
  tally.print(isa());
}

// gouraud, diffuse only, unit ends: the terminator bound of docs/MATH.md §5.5 (bounds.hpp gouraud_model_bound), plus
// the rounding of the two exactly shaded ends (as exact-naive at kappa 1: 12u) and of the interpolation (3u).
TEST_P(Accuracy, GouraudWithinTerminatorBound) {
  std::mt19937 rng(1003);
  Tally tally;
  int checked = 0;
  for (int k = 0; k < scaled(160); ++k) {
    const Case c = make_case(rng, -1.0, isa());
    if (!c.sc.unit_ends) continue;
    const Shaded out = shade_with(c, Method::gouraud, isa(), k % 16);
    const Arc arc = arc_of(c.sc.span);
    check_pixels(
        label_of(isa(), Method::gouraud, c.label), out, c.phong,
        [&](int i) {
          const double t = arc.m > 0 ? double(i) / arc.m : 0.0;
          return gouraud_model_bound(c.terms, arc, t) + intensity_error(c.terms, 15.0 * kU);
        },
        tally, "gouraud diffuse");
    ++checked;
  }
  EXPECT_GT(checked, 0);
  tally.print(isa());
}

// angular, bisection: slerp at float32 level (docs/MATH.md §5.7, §7.2), and standard Phong within the slerp/Phong gap
// (docs/MATH.md §3.2, per pixel; for non-unit ends the same formula carries the end-length term of §3.3).
TEST_P(Accuracy, SlerpMethodsFollowSlerpAndStayWithinTheGap) {
  std::mt19937 rng(1004);
  Tally tally;
  for (double n : kExponents) {
    for (int k = 0; k < scaled(48); ++k) {
      const Case c = make_case(rng, n, isa());
      if (c.sc.span.count < 2) continue;
      const Arc arc = arc_of(c.sc.span);
      for (Method m : {Method::angular, Method::bisection}) {
        const Shaded out = shade_with(c, m, isa(), k % 16);
        // Spans that come near zero (or whose end lengths differ more than 4x) have no arc worth following: the
        // slerp methods shade them on the careful exact path (method_slerp.inl unit_ends), within exact's bound.
        if (may_take_careful_path(c.sc.span)) {
          bool exact_everywhere = true;
          for (int i = 0; i < c.sc.span.count; ++i) {
            exact_everywhere = exact_everywhere && std::fabs(out.intensity[std::size_t(i)] - c.phong[std::size_t(i)]) <=
                                                       exact_bound(Method::exact_naive, c.terms, c.sc.span, i);
          }
          if (exact_everywhere) continue;
        }
        const int levels = bisection_levels(arc);
        const double e = slerp_float_error(m, arc, levels);
        // bisection interpolates linearly between its level-J nodes (J = ceil(log2 m), docs/MATH.md §5.8): residual
        // d = 1 - cos(psi / 2^(J+1)) <= psi^2 / (8 m^2) against slerp (docs/MATH.md §4.2); angular has no residual.
        const double own = m == Method::bisection
                               ? residual_error(c.terms, 1.0 - std::cos(arc.psi / std::ldexp(1.0, levels + 1)))
                               : 0.0;
        const std::string label = label_of(isa(), m, c.label);
        check_pixels(
            label + " vs slerp", out, c.slerp, [&](int) { return own + intensity_error(c.terms, e); }, tally,
            std::string(method_name(m)) + " vs slerp " + material_name(n));
        check_pixels(
            label + " vs phong", out, c.phong,
            [&](int i) {
              return own + turn_error(c.terms, slerp_phong_gap(arc, double(i) / arc.m)) + intensity_error(c.terms, e);
            },
            tally, std::string(method_name(m)) + " vs phong " + material_name(n));
      }
    }
  }
  tally.print(isa());
}

// adaptive: against standard Phong within tolerance_lsb for every pixel (tolerance 0: as exact, i.e. within
// exact's float bound), and, on the spans it shaded along the arc (bisection), against slerp within the residual
// of its stop level: kd d + ks (1 - (1-d)^n), d = 1 - cos(psi / 2^(j+1)), j the first level with d <= d_max
// (docs/MATH.md §4.2, §4.3). Float rounding is added to both (the tolerance is the method's budget in exact arithmetic,
// docs/MATH.md §5.9; prepare() keeps 2 % of it for rounding, less than exact's own float error at high n).
// Which spans bisect is the kernel's choice (spanshade.h: only tier-2 spans >= 128 px follow slerp; others are
// shaded along Phong's direction); a span counts as bisected when its output is unambiguously closer to slerp
// than to Phong (4x in max norm). Besides the random spans, spans with ends of length ratio 1.5-2 and psi < 0.3
// deg are shaded: no length approximation fits them (|P| varies by 2x) and their arc is within the tolerance.
class AdaptiveCheck {
 public:
  explicit AdaptiveCheck(Isa isa) : isa_(isa) {}
  void run(const Case& c, double n, int offset) {
    const Arc arc = c.sc.span.count > 1 ? arc_of(c.sc.span) : Arc{};
    for (float tol : kTolerances) {
      ShadingSetup s = c.setup;
      s.method = Method::adaptive;
      s.tolerance_lsb = tol;
      const Shader shader = must_prepare(s);
      const std::string label = label_of(isa_, Method::adaptive, c.label + ", tolerance " + std::to_string(tol));
      const Shaded out = shade_checked(shader, c.sc.span, offset, label);
      EXPECT_TRUE(outputs_sane(out, s)) << label;
      const std::string key = "adaptive tol " + std::to_string(tol).substr(0, 4) + " " + material_name(n);
      check_pixels(
          label + " vs phong", out, c.phong,
          [&](int i) { return tol / 255.0 + exact_bound(Method::exact, c.terms, c.sc.span, i); }, tally_,
          key + " vs phong");
      if (tol == 0.0f || c.sc.span.count < 2) continue;
      double to_slerp = 0.0, to_phong = 0.0;
      for (std::size_t i = 0; i < out.intensity.size(); ++i) {
        to_slerp = std::max(to_slerp, std::fabs(out.intensity[i] - c.slerp[i]));
        to_phong = std::max(to_phong, std::fabs(out.intensity[i] - c.phong[i]));
      }
      if (!(4.0 * to_slerp < to_phong)) continue;
      // The stop level from the method's own d_max (which must fit the tolerance).
      const double d_max = detail::state_of(shader).prepared.d_max;
      EXPECT_LE(residual_error(c.terms, d_max), tol / 255.0) << label << ": d_max " << d_max << " exceeds the budget";
      // The kernel compares in float32 (d_max and 1 - cos each rounded, ~1e-7 relative): a relative slack a
      // hundred times that keeps this double recomputation from stopping one level past the kernel at a near tie.
      constexpr double kStopLevelSlack = 1e-5;
      int j = 0;
      while (j < 13 && 1.0 - std::cos(arc.psi / std::ldexp(1.0, j + 1)) > d_max * (1.0 + kStopLevelSlack)) ++j;
      const double d = 1.0 - std::cos(arc.psi / std::ldexp(1.0, j + 1));
      const double bound =
          residual_error(c.terms, d) + intensity_error(c.terms, slerp_float_error(Method::adaptive, arc, j));
      check_pixels(
          label + " vs slerp (stop level " + std::to_string(j) + ", d " + std::to_string(d) + ")", out, c.slerp,
          [&](int) { return bound; }, tally_, key + " vs slerp");
      ++bisected_[key];
    }
  }
  void print() const {
    tally_.print(isa_);
    for (const auto& [key, spans] : bisected_)
      std::printf("[ measured ] %s: %d spans along the arc\n", key.c_str(), spans);
  }

 private:
  Isa isa_;
  Tally tally_;
  std::map<std::string, int> bisected_;
};

TEST_P(Accuracy, AdaptiveWithinToleranceOfPhongAndResidualOfSlerp) {
  std::mt19937 rng(1005);
  AdaptiveCheck check(isa());
  for (double n : kExponents) {
    for (int k = 0; k < scaled(64); ++k) check.run(make_case(rng, n, isa()), n, k % 16);
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (double n : {-1.0, 8.0}) {
    for (int k = 0; k < scaled(24); ++k) {
      Case c = make_case(rng, n, isa());
      const int count = 128 + int(u01(rng) * 1920);
      c.sc = make_span(rng, count, 0.05 + 0.25 * u01(rng), 1.0, 1.5 + 0.5 * u01(rng));
      c.setup = random_setup(rng, c.sc.span, n, Method::adaptive, isa());
      c.lit = reference::lighting_from(c.setup);
      c.terms = terms_of(c.lit);
      c.phong.resize(std::size_t(count));
      c.slerp.resize(std::size_t(count));
      reference::phong_span(c.lit, c.sc.span, c.phong.data());
      reference::slerp_span(c.lit, c.sc.span, c.slerp.data());
      c.label = material_name(n) + ", count " + std::to_string(count) + ", psi " + std::to_string(c.sc.psi_deg) +
                " deg, end length ratio >= 1.5";
      check.run(c, n, k % 16);
    }
  }
  check.print();
}

INSTANTIATE_TEST_SUITE_P(AllIsas, Accuracy, ::testing::ValuesIn(kAllIsas), IsaParamName{});

}  // namespace
}  // namespace spanshade::test
