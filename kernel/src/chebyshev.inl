// The sphere-angle recurrence of the paper's ref. [6] on the coefficient pair (c, s) = (cos p phi, sin p phi):
// the slerp normal at pixel p is N(p) = c Na + s U, so running the recurrence on (c, s) is running it on N.
// Included inside a namespace by the kernels (per ISA) and by the stability tool, so each copy is compiled
// with its includer's flags. Needs <cmath>.

// Stable form (docs/MATH.md §5.7): kappa = 4 sin^2(phi/2); D(p+1) = D(p) - kappa N(p); N(p+1) = N(p) + D(p+1),
// re-seeded from a direct evaluation every kReseed pixels, where N += D would start to lose the increment.
struct ChebyshevStable {
  static constexpr int kReseed = 256;
  double phi = 0.0;
  float kappa = 0.0f;
  float c = 1.0f, s = 0.0f;    // N(p)
  float dc = 0.0f, ds = 0.0f;  // D(p) = N(p) - N(p-1), evaluated in closed form at a seed
  int p = 0;

  void start(double step) noexcept {
    phi = step;
    const double half = std::sin(0.5 * step);
    kappa = static_cast<float>(4.0 * half * half);
    seed(0);
  }
  // N(q) = (cos q phi, sin q phi); D(q) = 2 sin(phi/2) (-sin((q - 1/2) phi), cos((q - 1/2) phi)), no cancellation.
  void seed(int q) noexcept {
    p = q;
    c = static_cast<float>(std::cos(q * phi));
    s = static_cast<float>(std::sin(q * phi));
    const double chord = 2.0 * std::sin(0.5 * phi);
    const double mid = (q - 0.5) * phi;
    dc = static_cast<float>(-chord * std::sin(mid));
    ds = static_cast<float>(chord * std::cos(mid));
  }
  void next() noexcept {
    if ((p + 1) % kReseed == 0) {
      seed(p + 1);
      return;
    }
    // D(p+1) = D(p) - kappa N(p), N(p+1) = N(p) + D(p+1)
    dc = dc - kappa * c;
    ds = ds - kappa * s;
    c = c + dc;
    s = s + ds;
    ++p;
  }
};

// The paper's form, kept to show its float32 drift: N(p+1) = 2 cos(phi) N(p) - N(p-1).
struct ChebyshevNaive {
  float two_cos = 2.0f;
  float c = 1.0f, s = 0.0f, pc = 1.0f, ps = 0.0f;  // N(p), N(p-1)
  int p = 0;
  void start(double step) noexcept {
    const float cphi = static_cast<float>(std::cos(step));
    two_cos = 2.0f * cphi;
    pc = 1.0f;
    ps = 0.0f;
    c = cphi;
    s = static_cast<float>(std::sin(step));
    p = 1;
  }
  void next() noexcept {
    const float nc = two_cos * c - pc;
    const float ns = two_cos * s - ps;
    pc = c;
    ps = s;
    c = nc;
    s = ns;
    ++p;
  }
};
