// The stiff and extreme input families of `spanshade stability`:
// each family is a list of (setup, span) cases plus the behaviour the library documents for it.
#pragma once

#include <spanshade/spanshade.h>

#include <string>
#include <vector>

namespace spanshade::stability {

struct Case {
  ShadingSetup setup;  // method and isa are filled in by the caller
  Span span;
};

struct Family {
  std::string name;       // short row label, stable across runs (the JSON key)
  std::string behaviour;  // what spanshade.h / docs/MATH.md document for these inputs (fallbacks named)
  // true: the documented result is ambient only on every pixel (non-finite inputs), and the error is
  // measured against that; false: against float64 standard Phong (reference::phong_span).
  bool ambient_reference = false;
  std::vector<Case> cases;
};

// Every family, in table order. quick: fewer random orientations and shorter power-of-two sweeps.
std::vector<Family> build_families(bool quick);

}  // namespace spanshade::stability
