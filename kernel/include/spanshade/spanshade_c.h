/* spanshade C API: the same kernels as spanshade.h, for C and for foreign-function interfaces.
 *
 * Plain C99: fixed-width integers, floats, no allocation. Enum values are ints (SPANSHADE_METHOD_*,
 * SPANSHADE_ISA_*, SPANSHADE_STATUS_*); structs that mirror the C++ API have the same layout as their
 * C++ counterparts (checked with static_assert in c_api.cpp).
 *
 *   spanshade_setup setup;
 *   spanshade_setup_init(&setup);                 // the C++ ShadingSetup defaults: one light, diffuse only
 *   setup.method = SPANSHADE_METHOD_ADAPTIVE;
 *   spanshade_shader shader;                      // fixed size, caller-owned: nothing to free
 *   int s = spanshade_prepare(&setup, &shader);
 *   if (s != SPANSHADE_STATUS_OK) fprintf(stderr, "%s\n", spanshade_status_message(s));
 *   for each span:  spanshade_shade_span(&shader, &span, intensity_row + x0, rgba_row + x0);
 *
 * Shading model, numerical contract and thread safety are those of spanshade.h: a prepared shader is
 * immutable and may be shared between threads (and copied with memcpy); shade_span never allocates and
 * writes exactly span->count entries of each non-null output.
 */
#ifndef SPANSHADE_SPANSHADE_C_H
#define SPANSHADE_SPANSHADE_C_H

#include <stdint.h>

/* Same definition as in spanshade.h, so the two headers may be included together in either order. */
#ifndef SPANSHADE_API
#if defined(_WIN32)
#define SPANSHADE_API
#else
#define SPANSHADE_API __attribute__((visibility("default")))
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- constants (equal to the C++ kMaxLights, kMaxExponent, kMaxCoefficient, kMaxSpanPixels, kMethodCount,
 *      kIsaCount) ---- */
#define SPANSHADE_MAX_LIGHTS 4
#define SPANSHADE_MAX_EXPONENT 4096.0f
#define SPANSHADE_MAX_COEFFICIENT 0x1p64f /* largest ambient, diffuse * intensity, specular * intensity */
#define SPANSHADE_MAX_SPAN_PIXELS (1 << 20)
#define SPANSHADE_METHOD_COUNT 9
#define SPANSHADE_ISA_COUNT 5

/* ---- methods: names "exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection",
 *      "adaptive", "floor" (see spanshade.h for what each computes and its error bound) ---- */
enum {
  SPANSHADE_METHOD_EXACT_NAIVE = 0,
  SPANSHADE_METHOD_EXACT = 1,
  SPANSHADE_METHOD_EXACT_IEEE = 2,
  SPANSHADE_METHOD_GOURAUD = 3,
  SPANSHADE_METHOD_LYON = 4,
  SPANSHADE_METHOD_ANGULAR = 5,
  SPANSHADE_METHOD_BISECTION = 6,
  SPANSHADE_METHOD_ADAPTIVE = 7,
  SPANSHADE_METHOD_FLOOR = 8
};

/* ---- instruction sets: names "scalar", "sse41", "avx2", "avx512", "neon", "best" (x86 builds have the first
 *      four, AArch64 builds scalar and neon) ---- */
enum {
  SPANSHADE_ISA_SCALAR = 0,
  SPANSHADE_ISA_SSE41 = 1,
  SPANSHADE_ISA_AVX2 = 2,
  SPANSHADE_ISA_AVX512 = 3,
  SPANSHADE_ISA_NEON = 4,
  SPANSHADE_ISA_BEST = 255 /* the process default: SPANSHADE_ISA if set, else the best supported ISA */
};

/* ---- status codes (spanshade::Status); spanshade_status_message() explains each ---- */
enum {
  SPANSHADE_STATUS_OK = 0,
  SPANSHADE_STATUS_BAD_METHOD,
  SPANSHADE_STATUS_BAD_ISA,
  SPANSHADE_STATUS_ISA_NOT_COMPILED,
  SPANSHADE_STATUS_ISA_NOT_SUPPORTED,
  SPANSHADE_STATUS_BAD_ENV_ISA,
  SPANSHADE_STATUS_ENV_ISA_NOT_SUPPORTED,
  SPANSHADE_STATUS_BAD_TOLERANCE,
  SPANSHADE_STATUS_BAD_EXPONENT,
  SPANSHADE_STATUS_BAD_COEFFICIENT,
  SPANSHADE_STATUS_BAD_LIGHT_COUNT,
  SPANSHADE_STATUS_BAD_LIGHT_DIRECTION,
  SPANSHADE_STATUS_UNSUPPORTED_LIGHT,
  SPANSHADE_STATUS_UNSUPPORTED_VIEWER,
  SPANSHADE_STATUS_NULL_ARGUMENT,
  SPANSHADE_STATUS_BAD_COUNT,
  SPANSHADE_STATUS_BAD_SHADER,
  SPANSHADE_STATUS_BAD_LIGHT_POSITION,
  SPANSHADE_STATUS_BAD_ATTENUATION,
  SPANSHADE_STATUS_BAD_SPOT,
  SPANSHADE_STATUS_UNSUPPORTED_METHOD,
  SPANSHADE_STATUS_BAD_FORMAT
};

/* ---- packed output layouts (spanshade::PixelFormat): names "rgba8", "bgra8" ---- */
enum {
  SPANSHADE_FORMAT_RGBA8 = 0, /* r | g<<8 | b<<16 | a<<24: bytes R, G, B, A in memory */
  SPANSHADE_FORMAT_BGRA8 = 1  /* b | g<<8 | r<<16 | a<<24: the word 0xAARRGGBB (XRGB/ARGB surfaces, DIBs) */
};
#define SPANSHADE_FORMAT_COUNT 2
SPANSHADE_API const char* spanshade_pixel_format_name(int format);
/* What the float output receives (spanshade::FloatFormat): count floats clamp(I, 0, 1), or 2 count floats, the
 * unclamped factors T_d of every pixel then T_s (spanshade.h). */
enum { SPANSHADE_FLOAT_INTENSITY = 0, SPANSHADE_FLOAT_TWO_TERMS = 1 };
#define SPANSHADE_FLOAT_FORMAT_COUNT 2
SPANSHADE_API const char* spanshade_float_format_name(int float_format);

enum { SPANSHADE_LIGHT_DIRECTIONAL = 0, SPANSHADE_LIGHT_POINT = 1, SPANSHADE_LIGHT_SPOT = 2 };
enum { SPANSHADE_VIEWER_INFINITE = 0, SPANSHADE_VIEWER_HALF_VECTOR = 1, SPANSHADE_VIEWER_LOCAL = 2 };

/* ---- shading setup: mirrors spanshade::ShadingSetup field for field ---- */
typedef struct spanshade_material {
  float ambient;
  float diffuse;
  float specular;           /* 0 selects the diffuse-only kernels */
  float exponent;           /* Blinn-Phong exponent in [0, SPANSHADE_MAX_EXPONENT] */
  float colour[3];          /* r, g, b in [0, 1]: the diffuse colour D */
  float specular_colour[3]; /* S, in [0, 1]; white by default */
  float ambient_colour[3];  /* A, in [0, 1]; all three negative (the default): A = D */
} spanshade_material;

typedef struct spanshade_light {
  uint8_t kind;       /* SPANSHADE_LIGHT_* */
  float direction[3]; /* directional: from the surface towards the light; normalized by prepare */
  float position[3];  /* point and spot: in the space of the span positions (p0, dp) */
  float intensity;
  float attenuation[3];  /* point and spot: k_c, k_l, k_q of intensity / (k_c + k_l d + k_q d^2), d the true
                            distance; {1, 0, 0} (the default) is none */
  float spot_axis[3];    /* spot: the cone's axis from the light outwards */
  float spot_cutoff_deg; /* spot: half-angle in [0, 90], or 180 (no cone) */
  float spot_exponent;   /* spot: falloff exponent on -L.S, in [0, SPANSHADE_MAX_EXPONENT] */
  float colour[3];       /* r, g, b in [0, 1]: scales this light's terms per rgba channel; white by default */
} spanshade_light;

typedef struct spanshade_viewer {
  uint8_t kind;       /* SPANSHADE_VIEWER_* */
  float direction[3]; /* infinite: from the surface towards the viewer */
  float position[3];  /* local: the eye, in the space of the span positions */
} spanshade_viewer;

typedef struct spanshade_setup {
  spanshade_material material;
  spanshade_light lights[SPANSHADE_MAX_LIGHTS];
  int32_t light_count;
  spanshade_viewer viewer;
  float half_vectors[SPANSHADE_MAX_LIGHTS][3]; /* only for SPANSHADE_VIEWER_HALF_VECTOR */
  uint8_t method;                              /* SPANSHADE_METHOD_* */
  float tolerance_lsb;                         /* adaptive's error budget in 8-bit LSB; 0 means exact */
  uint8_t isa;                                 /* SPANSHADE_ISA_*; BEST or a forced ISA */
  uint8_t format;                              /* SPANSHADE_FORMAT_*: the packed output's byte order */
  uint8_t float_format;                        /* SPANSHADE_FLOAT_*: what the float output receives */
} spanshade_setup;

/* Fills *setup with the defaults of the C++ ShadingSetup{} (ambient 0.1, diffuse 0.9, one light along +z,
 * infinite viewer along +z, method exact, tolerance 0.5 LSB, ISA best). Null is ignored. */
SPANSHADE_API void spanshade_setup_init(spanshade_setup* setup);

/* ---- prepared shader: opaque, fixed size, caller-owned (stack, struct member or array element) ---- */
/* Size and alignment are ABI (the C++ spanshade::Shader's, kShaderSize); the contents are private. */
#define SPANSHADE_SHADER_SIZE 4096
typedef struct spanshade_shader {
  union {
    uint64_t align_; /* 8-byte alignment, as the C++ Shader it holds */
    unsigned char bytes[SPANSHADE_SHADER_SIZE];
  } opaque;
} spanshade_shader;

/* Validates *setup and fills *shader with everything shade_span needs (spanshade::prepare). Returns
 * SPANSHADE_STATUS_OK, a parameter error, or NULL_ARGUMENT if either pointer is null. On failure the
 * shader is left unusable: shade_span then returns SPANSHADE_STATUS_BAD_SHADER. */
SPANSHADE_API int spanshade_prepare(const spanshade_setup* setup, spanshade_shader* shader);

/* What prepare chose (spanshade::shader_isa / shader_method). For a null or unprepared shader: ISA BEST and
 * METHOD EXACT; spanshade_shader_prepared returns 1 only for a shader spanshade_prepare filled. */
SPANSHADE_API int spanshade_shader_prepared(const spanshade_shader* shader);
SPANSHADE_API int spanshade_shader_isa(const spanshade_shader* shader);
SPANSHADE_API int spanshade_shader_method(const spanshade_shader* shader);

/* ---- spans: mirrors spanshade::Span. Pixel i has the unnormalized normal n0 + i*dn and the homogeneous
 *      position p0 + i*dp = (X/w, Y/w, Z/w, 1/w) (read only with point/spot lights or a local viewer; an
 *      affine host passes w = 1: p0 = {X, Y, Z, 1}, dp = {dX, dY, dZ, 0}; see spanshade.h, Span). ---- */
typedef struct spanshade_span {
  int32_t count;
  float n0[3];
  float dn[3];
  float p0[4]; /* spanshade_span_between sets {0, 0, 0, 1} */
  float dp[4]; /* and {0, 0, 0, 0} */
} spanshade_span;

/* The span whose first pixel has normal na and whose last pixel (count - 1) has normal nb. */
SPANSHADE_API spanshade_span spanshade_span_between(int32_t count, const float na[3], const float nb[3]);

/* Shades one span into intensity (count floats; two_terms: 2 count) and rgba (count packed words), either
 * may be null. Returns OK, BAD_COUNT (count < 0 or > SPANSHADE_MAX_SPAN_PIXELS), BAD_SHADER (not prepared)
 * or NULL_ARGUMENT (shader or span null); nothing is written unless OK. */
SPANSHADE_API int spanshade_shade_span(const spanshade_shader* shader, const spanshade_span* span, float* intensity,
                                       uint32_t* rgba);

/* A span and where its pixels go (mirrors spanshade::SpanJob). */
typedef struct spanshade_span_job {
  spanshade_span span;
  float* intensity; /* span.count floats (two_terms: 2 span.count), or null */
  uint32_t* rgba;   /* span.count pixels, or null */
} spanshade_span_job;

/* Shades n spans: the same output as n calls of spanshade_shade_span. Every job is validated first: BAD_COUNT
 * (any count out of range), NULL_ARGUMENT or BAD_SHADER shades no job. n <= 0 does nothing. */
SPANSHADE_API int spanshade_shade_spans(const spanshade_shader* shader, const spanshade_span_job* jobs, int32_t n);

/* ---- span queue: mirrors spanshade::SpanQueue (spanshade/span_queue.h), for hosts that shade from a
 *      per-span hook. Each push() queues one span; the queue shades its spans in batches through
 *      spanshade_shade_spans when full and on spanshade_span_queue_flush. Pixels are written then, not by
 *      push: output pointers must stay valid until the flush, and C has no destructor, so flush before
 *      reading the pixels and before dropping the queue. One queue per thread (it is not synchronized);
 *      the shader may be shared, must stay where it is (the queue points to it) and must outlive the queue.
 *      Errors: validate first, write nothing; a refused span is not queued, and every queued span was
 *      checked, so a flush cannot fail. A queue points into itself: never memcpy it, init another. ---- */
#define SPANSHADE_SPAN_QUEUE_SIZE 8192
typedef struct spanshade_span_queue {
  union {
    uint64_t align_;
    unsigned char bytes[SPANSHADE_SPAN_QUEUE_SIZE];
  } opaque;
} spanshade_span_queue;

/* Makes *queue an empty queue shading with *shader. OK; NULL_ARGUMENT if either is null (queue untouched);
 * BAD_SHADER if the shader is not prepared (the queue is then initialized but refuses every push). */
SPANSHADE_API int spanshade_span_queue_init(spanshade_span_queue* queue, const spanshade_shader* shader);

/* Queues one span (pixel i to intensity[i] and rgba[i], either may be null) and shades the queue when it is
 * full. OK, BAD_COUNT (count < 0 or > SPANSHADE_MAX_SPAN_PIXELS), BAD_SHADER, or NULL_ARGUMENT (queue or span
 * null); a refused span is not queued. count 0 queues nothing. */
SPANSHADE_API int spanshade_span_queue_push(spanshade_span_queue* queue, const spanshade_span* span, float* intensity,
                                            uint32_t* rgba);

/* Shades every queued span now, in push order, and empties the queue. OK, BAD_SHADER (a queue on an
 * unprepared shader) or NULL_ARGUMENT. */
SPANSHADE_API int spanshade_span_queue_flush(spanshade_span_queue* queue);

/* Spans queued and not yet shaded (0 for a null queue). */
SPANSHADE_API int32_t spanshade_span_queue_size(const spanshade_span_queue* queue);

/* ---- triangles: mirrors spanshade::Triangle / TriangleSpan / shade_triangle (see spanshade.h) ---- */
typedef struct spanshade_triangle {
  float x[3], y[3];     /* screen positions in pixels, pixel centres at integer + 0.5 */
  float normal[3][3];   /* vertex normals, any length, interpolated affinely in screen space */
  float position[3][4]; /* vertex homogeneous positions (X/w, Y/w, Z/w, 1/w), as spanshade_span's p0 */
} spanshade_triangle;
typedef struct spanshade_triangle_span {
  int32_t x, y, count; /* pixels x .. x + count - 1 of row y */
  float* intensity;    /* count floats (two_terms: 2 count), or null */
  uint32_t* rgba;      /* count pixels, or null */
} spanshade_triangle_span;

/* Shades n spans of one triangle. Every count is validated first: BAD_COUNT shades nothing. NULL_ARGUMENT
 * if shader, triangle or (for n > 0) spans is null; n <= 0 does nothing. */
SPANSHADE_API int spanshade_shade_triangle(const spanshade_shader* shader, const spanshade_triangle* triangle,
                                           const spanshade_triangle_span* spans, int32_t n);

/* ---- names and queries. Names are static strings; unknown values give "unknown". ---- */
SPANSHADE_API const char* spanshade_method_name(int method);
SPANSHADE_API int spanshade_method_from_name(const char* name, int* method); /* 1 if found, else 0 */
SPANSHADE_API int spanshade_method_uses_tolerance(int method);               /* 1 only for adaptive */
SPANSHADE_API const char* spanshade_isa_name(int isa);
SPANSHADE_API int spanshade_isa_from_name(const char* name, int* isa); /* 1 if found ("best" too) */
SPANSHADE_API int spanshade_isa_compiled(int isa);                     /* 1 if built into the library */
SPANSHADE_API int spanshade_isa_supported(int isa);                    /* 1 if compiled and CPU + OS have it */
SPANSHADE_API int spanshade_default_isa(void);                         /* what SPANSHADE_ISA_BEST resolves to */
SPANSHADE_API int spanshade_default_isa_status(void);                  /* OK, or why SPANSHADE_ISA is refused */
SPANSHADE_API const char* spanshade_status_message(int status);

#ifdef __cplusplus
}
#endif

#endif /* SPANSHADE_SPANSHADE_C_H */
