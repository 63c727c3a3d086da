/* The C API, compiled as C99: every method on every supported ISA must give the C++ API's output bit for
 * bit, the error paths must report the C++ statuses, and nothing may be written outside a span. */
#include <spanshade/spanshade_c.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cxx_side.hpp"

static int g_failures = 0;

#define CHECK(cond, ...)                                                       \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++g_failures;                                                            \
      fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                            \
      fputc('\n', stderr);                                                     \
    }                                                                          \
  } while (0)

enum { kMaxCount = 100, kCanary = 8 };
static const uint32_t kCanaryBits = 0xA5A5A5A5u;

/* The CASE_* setup of cxx_side.cpp, built through the C API from spanshade_setup_init's defaults. */
static spanshade_setup case_setup(int method, int isa, int specular) {
  spanshade_setup s;
  spanshade_setup_init(&s);
  s.material.ambient = CASE_AMBIENT;
  s.material.diffuse = CASE_DIFFUSE;
  s.material.specular = specular ? CASE_SPECULAR : 0.0f;
  s.material.exponent = CASE_EXPONENT;
  s.light_count = 2;
  s.lights[1].direction[0] = 1.0f;
  s.lights[1].direction[1] = 1.0f;
  s.lights[1].direction[2] = 2.0f;
  s.lights[1].intensity = 0.5f;
  s.method = (uint8_t)method;
  s.isa = (uint8_t)isa;
  s.tolerance_lsb = CASE_TOLERANCE;
  return s;
}

/* Output buffers with kCanary guard words on both sides of the span. */
typedef struct {
  float intensity[kCanary + kMaxCount + kCanary];
  uint32_t rgba[kCanary + kMaxCount + kCanary];
} buffers;

static void fill_canaries(buffers* b) {
  int i;
  for (i = 0; i < kCanary + kMaxCount + kCanary; ++i) {
    memcpy(&b->intensity[i], &kCanaryBits, sizeof(float));
    b->rgba[i] = kCanaryBits;
  }
}

static int canaries_intact(const buffers* b, int count) {
  int i;
  for (i = 0; i < kCanary + kMaxCount + kCanary; ++i) {
    uint32_t bits;
    if (i >= kCanary && i < kCanary + count) continue;
    memcpy(&bits, &b->intensity[i], sizeof bits);
    if (bits != kCanaryBits || b->rgba[i] != kCanaryBits) return 0;
  }
  return 1;
}

static void test_names(void) {
  int i, value = -1;
  for (i = 0; i < SPANSHADE_METHOD_COUNT; ++i) {
    const char* name = spanshade_method_name(i);
    CHECK(spanshade_method_from_name(name, &value) == 1 && value == i, "method %d (%s)", i, name);
    CHECK(spanshade_method_uses_tolerance(i) == (i == SPANSHADE_METHOD_ADAPTIVE), "method %s", name);
  }
  CHECK(strcmp(spanshade_method_name(SPANSHADE_METHOD_EXACT_IEEE), "exact-ieee") == 0, "exact-ieee");
  CHECK(strcmp(spanshade_method_name(SPANSHADE_METHOD_COUNT), "unknown") == 0, "one past the last method");
  CHECK(strcmp(spanshade_method_name(256), "unknown") == 0, "256 must not wrap to method 0");
  CHECK(strcmp(spanshade_method_name(-1), "unknown") == 0, "-1");
  CHECK(spanshade_method_from_name("phong", &value) == 0, "phong is no method");
  CHECK(spanshade_method_from_name(NULL, &value) == 0, "null name");
  for (i = 0; i < SPANSHADE_ISA_COUNT; ++i) {
    const char* name = spanshade_isa_name(i);
    CHECK(spanshade_isa_from_name(name, &value) == 1 && value == i, "isa %d (%s)", i, name);
  }
  CHECK(spanshade_isa_from_name("best", &value) == 1 && value == SPANSHADE_ISA_BEST, "best");
  CHECK(strcmp(spanshade_isa_name(SPANSHADE_ISA_AVX512), "avx512") == 0, "avx512");
  CHECK(strcmp(spanshade_isa_name(SPANSHADE_ISA_NEON), "neon") == 0, "neon");
  CHECK(strcmp(spanshade_isa_name(SPANSHADE_ISA_BEST + 1), "unknown") == 0, "256 must not wrap to scalar");
  for (i = 0; i <= SPANSHADE_STATUS_BAD_FORMAT; ++i) {
    CHECK(strcmp(spanshade_status_message(i), cxx_status_message(i)) == 0, "status %d", i);
  }
  CHECK(strcmp(spanshade_status_message(SPANSHADE_STATUS_OK), "ok") == 0, "ok");
}

static void test_isa_queries(void) {
  int i;
  CHECK(spanshade_isa_compiled(SPANSHADE_ISA_SCALAR) && spanshade_isa_supported(SPANSHADE_ISA_SCALAR), "scalar");
  for (i = 0; i < SPANSHADE_ISA_COUNT; ++i) {
    CHECK(!spanshade_isa_supported(i) || spanshade_isa_compiled(i), "isa %s supported but not compiled",
          spanshade_isa_name(i));
  }
  CHECK(!spanshade_isa_compiled(SPANSHADE_ISA_BEST) && !spanshade_isa_compiled(-3), "out of range");
  if (spanshade_default_isa_status() == SPANSHADE_STATUS_OK) {
    CHECK(spanshade_isa_supported(spanshade_default_isa()), "default isa %s",
          spanshade_isa_name(spanshade_default_isa()));
  }
}

/* One span through both APIs; outputs must match bit for bit. */
static void compare_span(int method, int isa, int specular, int count, const float n0[3], const float dn[3]) {
  buffers c_out, cxx_out;
  spanshade_setup setup = case_setup(method, isa, specular);
  spanshade_shader shader;
  spanshade_span span;
  int c_status, cxx_status, i;
  fill_canaries(&c_out);
  fill_canaries(&cxx_out);
  span.count = count;
  memcpy(span.n0, n0, sizeof span.n0);
  memcpy(span.dn, dn, sizeof span.dn);
  c_status = spanshade_prepare(&setup, &shader);
  if (c_status == SPANSHADE_STATUS_OK) {
    c_status = spanshade_shade_span(&shader, &span, c_out.intensity + kCanary, c_out.rgba + kCanary);
  }
  cxx_status = cxx_shade(method, isa, specular, count, n0, dn, cxx_out.intensity + kCanary, cxx_out.rgba + kCanary);
  CHECK(c_status == cxx_status, "%s/%s count %d: status %d vs %d", spanshade_method_name(method),
        spanshade_isa_name(isa), count, c_status, cxx_status);
  CHECK(c_status == SPANSHADE_STATUS_OK, "%s/%s: %s", spanshade_method_name(method), spanshade_isa_name(isa),
        spanshade_status_message(c_status));
  CHECK(canaries_intact(&c_out, count), "%s/%s count %d wrote outside the span", spanshade_method_name(method),
        spanshade_isa_name(isa), count);
  for (i = 0; i < count; ++i) {
    const int k = kCanary + i;
    if (memcmp(&c_out.intensity[k], &cxx_out.intensity[k], sizeof(float)) != 0 || c_out.rgba[k] != cxx_out.rgba[k]) {
      CHECK(0, "%s/%s specular %d count %d pixel %d: C %.9g %08x, C++ %.9g %08x", spanshade_method_name(method),
            spanshade_isa_name(isa), specular, count, i, c_out.intensity[k], (unsigned)c_out.rgba[k],
            cxx_out.intensity[k], (unsigned)cxx_out.rgba[k]);
      return;
    }
  }
}

static void test_same_as_cxx(void) {
  static const int counts[] = {0, 1, 2, 7, 16, 33, kMaxCount};
  const float n0[3] = {-0.8f, 0.3f, 0.55f};
  const float dn[3] = {0.017f, -0.004f, 0.003f};
  int method, isa, specular;
  unsigned c;
  int compared = 0;
  for (isa = 0; isa < SPANSHADE_ISA_COUNT; ++isa) {
    if (!spanshade_isa_supported(isa)) continue;
    for (method = 0; method < SPANSHADE_METHOD_COUNT; ++method) {
      for (specular = 0; specular < 2; ++specular) {
        for (c = 0; c < sizeof counts / sizeof counts[0]; ++c) {
          compare_span(method, isa, specular, counts[c], n0, dn);
          ++compared;
        }
      }
    }
  }
  printf("compared %d spans (methods x supported ISAs x materials x counts) with the C++ API\n", compared);
}

static void test_batch_and_copy(void) {
  const float na[3] = {0.0f, -0.6f, 0.8f}, nb[3] = {0.7f, 0.1f, 0.7f};
  spanshade_setup setup = case_setup(SPANSHADE_METHOD_ADAPTIVE, SPANSHADE_ISA_BEST, 1);
  spanshade_shader shader, copy;
  spanshade_span_job jobs[3];
  float single[3][40], batched[3][40];
  uint32_t rgba_single[3][40], rgba_batched[3][40];
  int j;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare");
  memcpy(&copy, &shader, sizeof shader); /* a prepared shader is plain data */
  for (j = 0; j < 3; ++j) {
    jobs[j].span = spanshade_span_between(13 * j + 1, na, nb);
    jobs[j].intensity = batched[j];
    jobs[j].rgba = rgba_batched[j];
    CHECK(spanshade_shade_span(&copy, &jobs[j].span, single[j], rgba_single[j]) == SPANSHADE_STATUS_OK, "span %d", j);
  }
  CHECK(spanshade_shade_spans(&shader, jobs, 3) == SPANSHADE_STATUS_OK, "shade_spans");
  for (j = 0; j < 3; ++j) {
    const size_t n = (size_t)jobs[j].span.count;
    CHECK(memcmp(single[j], batched[j], n * sizeof(float)) == 0 &&
              memcmp(rgba_single[j], rgba_batched[j], n * sizeof(uint32_t)) == 0,
          "job %d differs from a single span", j);
  }
  /* span_between: the last pixel is nb */
  CHECK(jobs[2].span.n0[0] + 26.0f * jobs[2].span.dn[0] > 0.69f, "span_between end %g",
        jobs[2].span.n0[0] + 26.0f * jobs[2].span.dn[0]);
}

/* A triangle's spans through spanshade_shade_triangle equal the same spans as spanshade_span jobs (normal at
 * the first pixel centre and its x step), within float rounding of the planes; bad input is refused. */
static void test_triangle(void) {
  spanshade_setup setup = case_setup(SPANSHADE_METHOD_EXACT, SPANSHADE_ISA_BEST, 1);
  spanshade_shader shader;
  spanshade_triangle tri;
  spanshade_triangle_span spans[2];
  float out[2][24], ref[24];
  int k, i;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare");
  /* vertices (0.5, 0.5), (40.5, 0.5), (0.5, 40.5); the normals tilt along x and along y. */
  tri.x[0] = 0.5f, tri.y[0] = 0.5f, tri.x[1] = 40.5f, tri.y[1] = 0.5f, tri.x[2] = 0.5f, tri.y[2] = 40.5f;
  for (k = 0; k < 3; ++k) tri.normal[k][0] = tri.normal[k][1] = 0.0f, tri.normal[k][2] = 1.0f;
  tri.normal[1][0] = 0.6f, tri.normal[1][2] = 0.8f;
  tri.normal[2][1] = 0.6f, tri.normal[2][2] = 0.8f;
  for (k = 0; k < 2; ++k) {
    spans[k].x = 2, spans[k].y = 3 + 10 * k, spans[k].count = 24 - 10 * k;
    spans[k].intensity = out[k], spans[k].rgba = NULL;
  }
  CHECK(spanshade_shade_triangle(&shader, &tri, spans, 2) == SPANSHADE_STATUS_OK, "shade_triangle");
  for (k = 0; k < 2; ++k) {
    /* N(x, y) = n0 + (x - 0.5) (n1 - n0) / 40 + (y - 0.5) (n2 - n0) / 40 at pixel centre (x + 0.5, y + 0.5) */
    spanshade_span span;
    const float fx = (float)spans[k].x, fy = (float)spans[k].y;
    span.count = spans[k].count;
    span.n0[0] = fx * 0.6f / 40.0f, span.n0[1] = fy * 0.6f / 40.0f, span.n0[2] = 1.0f - (fx + fy) * 0.2f / 40.0f;
    span.dn[0] = 0.6f / 40.0f, span.dn[1] = 0.0f, span.dn[2] = -0.2f / 40.0f;
    CHECK(spanshade_shade_span(&shader, &span, ref, NULL) == SPANSHADE_STATUS_OK, "reference span %d", k);
    for (i = 0; i < span.count; ++i) {
      const float diff = ref[i] - out[k][i];
      CHECK(diff < 1e-5f && diff > -1e-5f, "triangle span %d pixel %d: %g vs %g", k, i, out[k][i], ref[i]);
    }
  }
  spans[1].count = -1;
  out[0][0] = -1.0f;
  CHECK(spanshade_shade_triangle(&shader, &tri, spans, 2) == SPANSHADE_STATUS_BAD_COUNT, "bad count");
  CHECK(out[0][0] == -1.0f, "a bad count shades nothing");
  CHECK(spanshade_shade_triangle(&shader, NULL, spans, 2) == SPANSHADE_STATUS_NULL_ARGUMENT, "null triangle");
  CHECK(spanshade_shade_triangle(&shader, &tri, NULL, 2) == SPANSHADE_STATUS_NULL_ARGUMENT, "null spans");
  CHECK(spanshade_shade_triangle(&shader, &tri, NULL, 0) == SPANSHADE_STATUS_OK, "no spans");
}

/* The span queue: many spans pushed one by one (the queue flushes itself when full) give the spans' own
 * spanshade_shade_span output bit for bit, written only at the flush; refused spans are not queued. */
static void test_span_queue(void) {
  enum { kSpans = 150, kMaxPixels = 24 };
  static float single[kSpans][kMaxPixels], queued[kSpans][kMaxPixels];
  static uint32_t rgba_single[kSpans][kMaxPixels], rgba_queued[kSpans][kMaxPixels];
  const float na[3] = {-0.4f, 0.5f, 0.75f}, nb[3] = {0.6f, -0.3f, 0.7f};
  spanshade_setup setup = case_setup(SPANSHADE_METHOD_ADAPTIVE, SPANSHADE_ISA_BEST, 1);
  spanshade_shader shader, unprepared;
  spanshade_span_queue queue;
  spanshade_span span, bad;
  int j, pushed_after = 0;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare");
  CHECK(spanshade_span_queue_init(&queue, &shader) == SPANSHADE_STATUS_OK, "queue init");
  memset(queued, 0, sizeof queued);
  for (j = 0; j < kSpans; ++j) {
    span = spanshade_span_between(1 + j % kMaxPixels, j % 2 ? na : nb, j % 2 ? nb : na);
    CHECK(spanshade_shade_span(&shader, &span, single[j], rgba_single[j]) == SPANSHADE_STATUS_OK, "span %d", j);
    CHECK(spanshade_span_queue_push(&queue, &span, queued[j], rgba_queued[j]) == SPANSHADE_STATUS_OK, "push %d", j);
    if (spanshade_span_queue_size(&queue) == 0)
      pushed_after = 0;
    else
      ++pushed_after;
  }
  CHECK(pushed_after > 0 && spanshade_span_queue_size(&queue) == pushed_after, "%d spans still queued",
        (int)spanshade_span_queue_size(&queue));
  CHECK(queued[kSpans - 1][0] == 0.0f, "push wrote before the flush");
  bad = span;
  bad.count = -2;
  CHECK(spanshade_span_queue_push(&queue, &bad, queued[0], NULL) == SPANSHADE_STATUS_BAD_COUNT, "bad count");
  CHECK(spanshade_span_queue_size(&queue) == pushed_after, "a refused span was queued");
  CHECK(spanshade_span_queue_flush(&queue) == SPANSHADE_STATUS_OK, "flush");
  CHECK(spanshade_span_queue_size(&queue) == 0, "flush empties the queue");
  for (j = 0; j < kSpans; ++j) {
    const size_t n = (size_t)(1 + j % kMaxPixels);
    CHECK(memcmp(single[j], queued[j], n * sizeof(float)) == 0 &&
              memcmp(rgba_single[j], rgba_queued[j], n * sizeof(uint32_t)) == 0,
          "queued span %d differs from spanshade_shade_span", j);
  }
  CHECK(spanshade_span_queue_init(NULL, &shader) == SPANSHADE_STATUS_NULL_ARGUMENT, "null queue");
  CHECK(spanshade_span_queue_init(&queue, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null shader");
  CHECK(spanshade_span_queue_push(&queue, NULL, NULL, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null span");
  CHECK(spanshade_span_queue_push(NULL, &span, NULL, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null queue push");
  CHECK(spanshade_span_queue_flush(NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null queue flush");
  CHECK(spanshade_span_queue_size(NULL) == 0, "null queue size");
  memset(&unprepared, 0, sizeof unprepared);
  CHECK(spanshade_span_queue_init(&queue, &unprepared) == SPANSHADE_STATUS_BAD_SHADER, "unprepared shader");
  CHECK(spanshade_span_queue_push(&queue, &span, queued[0], NULL) == SPANSHADE_STATUS_BAD_SHADER, "push, unprepared");
  CHECK(spanshade_span_queue_flush(&queue) == SPANSHADE_STATUS_BAD_SHADER, "flush, unprepared");
}

/* SPANSHADE_FORMAT_BGRA8: the RGBA8 pixels with the R and B bytes swapped; an unknown format is refused. */
static void test_pixel_format(void) {
  const float na[3] = {-0.4f, 0.5f, 0.75f}, nb[3] = {0.6f, -0.3f, 0.7f};
  spanshade_setup setup = case_setup(SPANSHADE_METHOD_EXACT, SPANSHADE_ISA_BEST, 1);
  spanshade_shader rgba, bgra;
  spanshade_span span = spanshade_span_between(32, na, nb);
  uint32_t a[32], b[32];
  int i;
  setup.material.colour[0] = 1.0f, setup.material.colour[1] = 0.5f, setup.material.colour[2] = 0.2f;
  CHECK(spanshade_prepare(&setup, &rgba) == SPANSHADE_STATUS_OK, "prepare rgba8");
  setup.format = SPANSHADE_FORMAT_BGRA8;
  CHECK(spanshade_prepare(&setup, &bgra) == SPANSHADE_STATUS_OK, "prepare bgra8");
  CHECK(spanshade_shade_span(&rgba, &span, NULL, a) == SPANSHADE_STATUS_OK, "rgba8 span");
  CHECK(spanshade_shade_span(&bgra, &span, NULL, b) == SPANSHADE_STATUS_OK, "bgra8 span");
  for (i = 0; i < 32; ++i) {
    const uint32_t swapped = (a[i] & 0xFF00FF00u) | ((a[i] & 0xFFu) << 16) | ((a[i] >> 16) & 0xFFu);
    CHECK(b[i] == swapped, "pixel %d: bgra8 %08x, rgba8 %08x", i, (unsigned)b[i], (unsigned)a[i]);
  }
  setup.format = SPANSHADE_FORMAT_COUNT;
  CHECK(spanshade_prepare(&setup, &bgra) == SPANSHADE_STATUS_BAD_FORMAT, "format out of range");
  CHECK(strcmp(spanshade_pixel_format_name(SPANSHADE_FORMAT_BGRA8), "bgra8") == 0, "bgra8 name");
  CHECK(strcmp(spanshade_pixel_format_name(-1), "unknown") == 0, "format -1");
}

/* The colour model from C: spanshade_setup_init's colours (white, A = D), a white specular colour on a coloured
 * material (the highlight whitens: G = round(255 (0.1 0.5 + 0.7 0.5 + 0.4)) = 204), a light colour, and two_terms'
 * unclamped factors T_d then T_s. */
static void test_colour_model(void) {
  spanshade_setup setup;
  spanshade_shader shader;
  spanshade_span span;
  uint32_t px[8];
  float terms[16];
  int i;
  spanshade_setup_init(&setup);
  CHECK(setup.material.specular_colour[1] == 1.0f && setup.material.ambient_colour[0] < 0.0f, "default colours");
  CHECK(setup.lights[0].colour[2] == 1.0f && setup.float_format == SPANSHADE_FLOAT_INTENSITY, "default light");
  setup.material.ambient = 0.1f, setup.material.diffuse = 0.7f, setup.material.specular = 0.4f;
  setup.material.colour[1] = 0.5f, setup.material.colour[2] = 0.25f;
  memset(&span, 0, sizeof span);
  span.count = 8;
  span.n0[2] = 1.0f;
  span.p0[3] = 1.0f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare colours");
  CHECK(spanshade_shade_span(&shader, &span, NULL, px) == SPANSHADE_STATUS_OK, "shade colours");
  for (i = 0; i < 8; ++i) CHECK(px[i] == 0xFF99CCFFu, "pixel %d: %08x, want ff99ccff", i, (unsigned)px[i]);
  setup.lights[0].colour[1] = 0.0f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare light colour");
  CHECK(spanshade_shade_span(&shader, &span, NULL, px) == SPANSHADE_STATUS_OK, "shade light colour");
  CHECK(((px[0] >> 8) & 0xFFu) == 13u, "green under a magenta light: ambient 0.05 only, got %u",
        (unsigned)((px[0] >> 8) & 0xFFu));
  setup.float_format = SPANSHADE_FLOAT_TWO_TERMS;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "prepare two_terms");
  CHECK(spanshade_shade_span(&shader, &span, terms, NULL) == SPANSHADE_STATUS_OK, "shade two_terms");
  CHECK(fabsf(terms[0] - 0.8f) < 1e-5f && fabsf(terms[8] - 0.4f) < 1e-5f, "T_d %g, T_s %g", (double)terms[0],
        (double)terms[8]);
  setup.float_format = SPANSHADE_FLOAT_FORMAT_COUNT;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_FORMAT, "float_format out of range");
  setup.float_format = SPANSHADE_FLOAT_INTENSITY;
  setup.lights[0].colour[0] = 1.5f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_COEFFICIENT, "light colour above 1");
  CHECK(strcmp(spanshade_float_format_name(SPANSHADE_FLOAT_TWO_TERMS), "two-terms") == 0, "two-terms name");
}

static void test_errors(void) {
  spanshade_setup setup;
  spanshade_shader shader;
  spanshade_span span;
  float out[4] = {-1.0f, -1.0f, -1.0f, -1.0f};
  spanshade_setup_init(&setup);
  memset(&span, 0, sizeof span);
  span.count = 4;
  span.n0[2] = 1.0f;
  CHECK(spanshade_prepare(NULL, &shader) == SPANSHADE_STATUS_NULL_ARGUMENT, "null setup");
  CHECK(spanshade_shader_prepared(&shader) == 0 && spanshade_shader_isa(&shader) == SPANSHADE_ISA_BEST &&
            spanshade_shader_method(&shader) == SPANSHADE_METHOD_EXACT,
        "accessors of an unprepared shader");
  CHECK(spanshade_shader_prepared(NULL) == 0, "accessors of a null shader");
  CHECK(spanshade_shade_span(&shader, &span, out, NULL) == SPANSHADE_STATUS_BAD_SHADER, "after a failed prepare");
  CHECK(spanshade_prepare(&setup, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null shader");
  memset(&shader, 0, sizeof shader);
  CHECK(spanshade_shade_span(&shader, &span, out, NULL) == SPANSHADE_STATUS_BAD_SHADER, "zeroed shader");
  CHECK(out[0] == -1.0f && out[3] == -1.0f, "a failed span wrote output");

  setup.method = SPANSHADE_METHOD_COUNT;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_METHOD, "bad method");
  spanshade_setup_init(&setup);
  setup.isa = SPANSHADE_ISA_COUNT;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_ISA, "bad isa");
  spanshade_setup_init(&setup);
  setup.light_count = SPANSHADE_MAX_LIGHTS + 1;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_LIGHT_COUNT, "light count");
  spanshade_setup_init(&setup);
  setup.material.exponent = SPANSHADE_MAX_EXPONENT * 2.0f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_EXPONENT, "exponent");
  spanshade_setup_init(&setup);
  setup.viewer.kind = SPANSHADE_VIEWER_LOCAL;
  setup.viewer.position[0] = NAN;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_LIGHT_POSITION, "local viewer at NaN");
  spanshade_setup_init(&setup);
  setup.lights[0].kind = SPANSHADE_LIGHT_POINT;
  setup.lights[0].attenuation[0] = -1.0f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_ATTENUATION, "negative attenuation");
  spanshade_setup_init(&setup);
  setup.lights[0].kind = SPANSHADE_LIGHT_SPOT;
  setup.lights[0].spot_cutoff_deg = 120.0f;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_BAD_SPOT, "spot cut-off");
  spanshade_setup_init(&setup);
  setup.lights[0].kind = SPANSHADE_LIGHT_POINT;
  setup.method = SPANSHADE_METHOD_GOURAUD;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_UNSUPPORTED_METHOD, "gouraud with a point light");

  spanshade_setup_init(&setup);
  setup.method = SPANSHADE_METHOD_ADAPTIVE;
  setup.isa = SPANSHADE_ISA_SCALAR;
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK && spanshade_shader_prepared(&shader) == 1 &&
            spanshade_shader_isa(&shader) == SPANSHADE_ISA_SCALAR &&
            spanshade_shader_method(&shader) == SPANSHADE_METHOD_ADAPTIVE,
        "accessors of a prepared shader");
  spanshade_setup_init(&setup);
  CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "defaults prepare");
  span.count = -1;
  CHECK(spanshade_shade_span(&shader, &span, out, NULL) == SPANSHADE_STATUS_BAD_COUNT, "negative count");
  span.count = SPANSHADE_MAX_SPAN_PIXELS + 1;
  CHECK(spanshade_shade_span(&shader, &span, NULL, NULL) == SPANSHADE_STATUS_BAD_COUNT, "count too large");
  CHECK(spanshade_shade_span(&shader, NULL, out, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null span");
  CHECK(spanshade_shade_span(NULL, &span, out, NULL) == SPANSHADE_STATUS_NULL_ARGUMENT, "null shader");
  CHECK(spanshade_shade_spans(&shader, NULL, 2) == SPANSHADE_STATUS_NULL_ARGUMENT, "null jobs");
  {
    /* A bad count in any job shades no job, also past the C wrapper's chunks of 64. */
    static spanshade_span_job jobs[70];
    static float outs[70][4];
    int j;
    for (j = 0; j < 70; ++j) {
      memset(&jobs[j], 0, sizeof jobs[j]);
      jobs[j].span.count = 4;
      jobs[j].span.n0[2] = 1.0f;
      jobs[j].intensity = outs[j];
      outs[j][0] = -1.0f;
    }
    jobs[66].span.count = -2;
    CHECK(spanshade_shade_spans(&shader, jobs, 70) == SPANSHADE_STATUS_BAD_COUNT, "bad count in job 66");
    for (j = 0; j < 70; ++j) CHECK(outs[j][0] == -1.0f, "job %d written although job 66 is bad", j);
  }
  CHECK(spanshade_shade_spans(&shader, NULL, 0) == SPANSHADE_STATUS_OK, "no jobs");
}

/* Point and spot lights and a local viewer through the C API: the same bits as the C++ API, every positional
 * method and supported ISA, on spans with perspective positions. */
static void test_positional(void) {
  static const int methods[] = {SPANSHADE_METHOD_EXACT, SPANSHADE_METHOD_EXACT_IEEE, SPANSHADE_METHOD_EXACT_NAIVE,
                                SPANSHADE_METHOD_ADAPTIVE, SPANSHADE_METHOD_FLOOR};
  int mi, isa, c;
  for (mi = 0; mi < (int)(sizeof methods / sizeof methods[0]); ++mi) {
    for (isa = 0; isa < SPANSHADE_ISA_COUNT; ++isa) {
      spanshade_setup setup;
      spanshade_shader shader;
      spanshade_span span;
      float got[40], want[40];
      uint32_t got_rgba[40], want_rgba[40];
      if (!spanshade_isa_supported(isa)) continue;
      spanshade_setup_init(&setup);
      setup.material.ambient = CASE_AMBIENT;
      setup.material.diffuse = CASE_DIFFUSE;
      setup.material.specular = CASE_SPECULAR;
      setup.material.exponent = CASE_EXPONENT;
      setup.light_count = 2;
      setup.lights[0].kind = SPANSHADE_LIGHT_POINT;
      setup.lights[0].position[0] = 1.0f;
      setup.lights[0].position[1] = 2.0f;
      setup.lights[0].position[2] = 3.0f;
      setup.lights[0].attenuation[1] = 0.1f;
      setup.lights[0].attenuation[2] = 0.02f;
      setup.lights[1].kind = SPANSHADE_LIGHT_SPOT;
      setup.lights[1].position[0] = -1.0f;
      setup.lights[1].position[1] = 1.0f;
      setup.lights[1].position[2] = 2.0f;
      setup.lights[1].spot_axis[2] = -1.0f;
      setup.lights[1].spot_cutoff_deg = 30.0f;
      setup.lights[1].spot_exponent = 2.0f;
      setup.viewer.kind = SPANSHADE_VIEWER_LOCAL;
      setup.viewer.position[2] = 1.0f;
      setup.method = (uint8_t)methods[mi];
      setup.isa = (uint8_t)isa;
      setup.tolerance_lsb = CASE_TOLERANCE;
      CHECK(spanshade_prepare(&setup, &shader) == SPANSHADE_STATUS_OK, "positional prepare, method %d", methods[mi]);
      memset(&span, 0, sizeof span);
      span.count = 40;
      span.n0[0] = -0.3f;
      span.n0[2] = 0.25f;
      span.dn[0] = 0.015f;
      for (c = 0; c < 4; ++c) {
        span.p0[c] = c == 3 ? 0.25f : (c == 0 ? -0.4f : -1.0f + 0.1f * (float)c);
        span.dp[c] = c == 0 ? 0.02f : (c == 3 ? 0.001f : 0.0f);
      }
      CHECK(spanshade_shade_span(&shader, &span, got, got_rgba) == SPANSHADE_STATUS_OK, "positional span");
      CHECK(cxx_shade_positional(methods[mi], isa, span.count, span.n0, span.dn, span.p0, span.dp, want, want_rgba) ==
                SPANSHADE_STATUS_OK,
            "positional C++ side");
      CHECK(memcmp(got, want, sizeof got) == 0 && memcmp(got_rgba, want_rgba, sizeof got_rgba) == 0,
            "positional: C and C++ differ (method %d, isa %d)", methods[mi], isa);
      CHECK(got[0] > CASE_AMBIENT, "positional: the lights reach the span");
    }
  }
}

int main(void) {
  test_names();
  test_positional();
  test_isa_queries();
  test_same_as_cxx();
  test_batch_and_copy();
  test_triangle();
  test_span_queue();
  test_pixel_format();
  test_colour_model();
  test_errors();
  if (g_failures != 0) {
    fprintf(stderr, "test_c_api: %d check(s) failed\n", g_failures);
    return 1;
  }
  printf("test_c_api: all checks passed (default isa %s)\n", spanshade_isa_name(spanshade_default_isa()));
  return 0;
}
