#include "bench_configs.hpp"

#include <method_traits.hpp>

#include <cstdio>

namespace spanshade::bench {

bool make_configs(const ShadingSetup& material, const std::vector<Isa>& isas, const std::vector<float>& tolerances,
                  std::vector<Config>* out, std::string* error) {
  out->clear();
  for (Isa isa : isas) {
    for (int mi = 0; mi < kMethodCount; ++mi) {
      const auto method = static_cast<Method>(mi);
      std::vector<float> tols = method_uses_tolerance(method) ? tolerances : std::vector<float>{NAN};
      for (float tol : tols) {
        ShadingSetup s = material;
        s.method = method;
        s.isa = isa;
        if (!std::isnan(tol)) s.tolerance_lsb = tol;
        Config c{method, isa, tol, Shader{}, Entry::spans};
        const Status st = prepare(s, &c.shader);
        // Methods that mean nothing for point and spot lights or a local viewer (gouraud, lyon, angular,
        // bisection) are refused by prepare(): such a scene times the others.
        if (st == Status::unsupported_method) continue;
        if (st != Status::ok) {
          *error = "prepare(" + config_label(c) + "): " + status_message(st);
          return false;
        }
        out->push_back(c);
        if (runs_on_triangle_planes(method)) {
          c.entry = Entry::triangles;
          out->push_back(c);
        }
        // The per-span entries at the library's default tolerance only: they are for hosts, not for the
        // tolerance sweep, and each costs a whole extra pass over every frame.
        if (timed_per_span(method) && (std::isnan(tol) || tol == ShadingSetup{}.tolerance_lsb)) {
          for (Entry e : {Entry::span, Entry::queue}) {
            c.entry = e;
            out->push_back(c);
          }
        }
      }
    }
  }
  return true;
}

std::string config_label(const Config& c) {
  std::string s = method_name(c.method);
  if (!std::isnan(c.tolerance_lsb)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "@%g", static_cast<double>(c.tolerance_lsb));
    s += buf;
  }
  return s + "/" + isa_name(c.isa) + "/" + entry_name(c.entry);
}

const char* entry_name(Entry e) {
  switch (e) {
    case Entry::spans: return "spans";
    case Entry::triangles: return "triangles";
    case Entry::span: return "span";
    case Entry::queue: return "queue";
  }
  return "?";
}

bool timed_per_span(Method m) { return m == Method::exact || m == Method::adaptive; }

bool runs_on_triangle_planes(Method m) { return detail::runs_on_triangle_planes(m); }

double contract_lsb(Method m, float tolerance_lsb, double exponent) {
  switch (m) {
    case Method::exact_naive:
    case Method::exact:
    case Method::exact_ieee: return (2e-6 + 1e-7 * exponent) * 255.0;  // "<= 2e-6 + 1e-7 n absolute"
    case Method::adaptive: return tolerance_lsb;                       // "<= tolerance_lsb"
    default: return -1.0;
  }
}

bool slerp_based(Method m) { return m == Method::angular || m == Method::bisection || m == Method::adaptive; }

}  // namespace spanshade::bench
