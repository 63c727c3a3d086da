// The C API (spanshade_c.h): thin wrappers over the C++ API. The mirrored structs have the C++ layout
// (checked below), so they are copied with memcpy, never cast; the opaque shader holds a C++ Shader.
#include <spanshade/spanshade_c.h>

#include <spanshade/span_queue.h>
#include <spanshade/spanshade.h>

#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>

namespace spanshade {
namespace {

// ---- the mirrors: same values, same sizes, same offsets ----
static_assert(SPANSHADE_MAX_LIGHTS == kMaxLights && SPANSHADE_MAX_EXPONENT == kMaxExponent &&
              SPANSHADE_MAX_COEFFICIENT == kMaxCoefficient && SPANSHADE_MAX_SPAN_PIXELS == kMaxSpanPixels &&
              SPANSHADE_METHOD_COUNT == kMethodCount && SPANSHADE_ISA_COUNT == kIsaCount);
static_assert(SPANSHADE_METHOD_EXACT_NAIVE == int(Method::exact_naive) &&
              SPANSHADE_METHOD_EXACT == int(Method::exact) && SPANSHADE_METHOD_EXACT_IEEE == int(Method::exact_ieee) &&
              SPANSHADE_METHOD_GOURAUD == int(Method::gouraud) && SPANSHADE_METHOD_LYON == int(Method::lyon) &&
              SPANSHADE_METHOD_ANGULAR == int(Method::angular) &&
              SPANSHADE_METHOD_BISECTION == int(Method::bisection) &&
              SPANSHADE_METHOD_ADAPTIVE == int(Method::adaptive) && SPANSHADE_METHOD_FLOOR == int(Method::floor));
static_assert(SPANSHADE_ISA_SCALAR == int(Isa::scalar) && SPANSHADE_ISA_SSE41 == int(Isa::sse41) &&
              SPANSHADE_ISA_AVX2 == int(Isa::avx2) && SPANSHADE_ISA_AVX512 == int(Isa::avx512) &&
              SPANSHADE_ISA_NEON == int(Isa::neon) && SPANSHADE_ISA_BEST == int(Isa::best));
static_assert(SPANSHADE_STATUS_OK == int(Status::ok) && SPANSHADE_STATUS_BAD_METHOD == int(Status::bad_method) &&
              SPANSHADE_STATUS_BAD_ISA == int(Status::bad_isa) &&
              SPANSHADE_STATUS_ISA_NOT_COMPILED == int(Status::isa_not_compiled) &&
              SPANSHADE_STATUS_ISA_NOT_SUPPORTED == int(Status::isa_not_supported) &&
              SPANSHADE_STATUS_BAD_ENV_ISA == int(Status::bad_env_isa) &&
              SPANSHADE_STATUS_ENV_ISA_NOT_SUPPORTED == int(Status::env_isa_not_supported) &&
              SPANSHADE_STATUS_BAD_TOLERANCE == int(Status::bad_tolerance) &&
              SPANSHADE_STATUS_BAD_EXPONENT == int(Status::bad_exponent) &&
              SPANSHADE_STATUS_BAD_COEFFICIENT == int(Status::bad_coefficient) &&
              SPANSHADE_STATUS_BAD_LIGHT_COUNT == int(Status::bad_light_count) &&
              SPANSHADE_STATUS_BAD_LIGHT_DIRECTION == int(Status::bad_light_direction) &&
              SPANSHADE_STATUS_UNSUPPORTED_LIGHT == int(Status::unsupported_light) &&
              SPANSHADE_STATUS_UNSUPPORTED_VIEWER == int(Status::unsupported_viewer) &&
              SPANSHADE_STATUS_NULL_ARGUMENT == int(Status::null_argument) &&
              SPANSHADE_STATUS_BAD_COUNT == int(Status::bad_count) &&
              SPANSHADE_STATUS_BAD_SHADER == int(Status::bad_shader) &&
              SPANSHADE_STATUS_BAD_LIGHT_POSITION == int(Status::bad_light_position) &&
              SPANSHADE_STATUS_BAD_ATTENUATION == int(Status::bad_attenuation) &&
              SPANSHADE_STATUS_BAD_SPOT == int(Status::bad_spot) &&
              SPANSHADE_STATUS_UNSUPPORTED_METHOD == int(Status::unsupported_method) &&
              SPANSHADE_STATUS_BAD_FORMAT == int(Status::bad_format));
static_assert(SPANSHADE_FORMAT_RGBA8 == int(PixelFormat::rgba8) && SPANSHADE_FORMAT_BGRA8 == int(PixelFormat::bgra8) &&
              SPANSHADE_FORMAT_COUNT == kPixelFormatCount);
static_assert(SPANSHADE_FLOAT_INTENSITY == int(FloatFormat::intensity) &&
              SPANSHADE_FLOAT_TWO_TERMS == int(FloatFormat::two_terms) &&
              SPANSHADE_FLOAT_FORMAT_COUNT == kFloatFormatCount);
static_assert(SPANSHADE_LIGHT_DIRECTIONAL == int(LightKind::directional) &&
              SPANSHADE_LIGHT_POINT == int(LightKind::point) && SPANSHADE_LIGHT_SPOT == int(LightKind::spot));
static_assert(SPANSHADE_VIEWER_INFINITE == int(ViewerKind::infinite) &&
              SPANSHADE_VIEWER_HALF_VECTOR == int(ViewerKind::half_vector) &&
              SPANSHADE_VIEWER_LOCAL == int(ViewerKind::local));
// Enum fields are uint8_t in C: the C++ enums must have that underlying type.
static_assert(std::is_same_v<std::underlying_type_t<Method>, std::uint8_t> &&
              std::is_same_v<std::underlying_type_t<Isa>, std::uint8_t> &&
              std::is_same_v<std::underlying_type_t<LightKind>, std::uint8_t> &&
              std::is_same_v<std::underlying_type_t<ViewerKind>, std::uint8_t> &&
              std::is_same_v<std::underlying_type_t<PixelFormat>, std::uint8_t> &&
              std::is_same_v<std::underlying_type_t<FloatFormat>, std::uint8_t>);

#define SPANSHADE_SAME_FIELD(C, Cxx, field) static_assert(offsetof(C, field) == offsetof(Cxx, field), #field)
static_assert(sizeof(spanshade_material) == sizeof(Material));
SPANSHADE_SAME_FIELD(spanshade_material, Material, ambient);
SPANSHADE_SAME_FIELD(spanshade_material, Material, diffuse);
SPANSHADE_SAME_FIELD(spanshade_material, Material, specular);
SPANSHADE_SAME_FIELD(spanshade_material, Material, exponent);
SPANSHADE_SAME_FIELD(spanshade_material, Material, colour);
SPANSHADE_SAME_FIELD(spanshade_material, Material, specular_colour);
SPANSHADE_SAME_FIELD(spanshade_material, Material, ambient_colour);
static_assert(sizeof(spanshade_light) == sizeof(Light));
SPANSHADE_SAME_FIELD(spanshade_light, Light, kind);
SPANSHADE_SAME_FIELD(spanshade_light, Light, direction);
SPANSHADE_SAME_FIELD(spanshade_light, Light, position);
SPANSHADE_SAME_FIELD(spanshade_light, Light, intensity);
SPANSHADE_SAME_FIELD(spanshade_light, Light, attenuation);
SPANSHADE_SAME_FIELD(spanshade_light, Light, spot_axis);
SPANSHADE_SAME_FIELD(spanshade_light, Light, spot_cutoff_deg);
SPANSHADE_SAME_FIELD(spanshade_light, Light, spot_exponent);
SPANSHADE_SAME_FIELD(spanshade_light, Light, colour);
static_assert(sizeof(spanshade_viewer) == sizeof(Viewer));
SPANSHADE_SAME_FIELD(spanshade_viewer, Viewer, kind);
SPANSHADE_SAME_FIELD(spanshade_viewer, Viewer, direction);
SPANSHADE_SAME_FIELD(spanshade_viewer, Viewer, position);
static_assert(sizeof(spanshade_setup) == sizeof(ShadingSetup));
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, material);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, lights);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, light_count);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, viewer);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, half_vectors);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, method);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, tolerance_lsb);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, isa);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, format);
SPANSHADE_SAME_FIELD(spanshade_setup, ShadingSetup, float_format);
static_assert(sizeof(spanshade_span) == sizeof(Span));
SPANSHADE_SAME_FIELD(spanshade_span, Span, count);
SPANSHADE_SAME_FIELD(spanshade_span, Span, n0);
SPANSHADE_SAME_FIELD(spanshade_span, Span, dn);
SPANSHADE_SAME_FIELD(spanshade_span, Span, p0);
SPANSHADE_SAME_FIELD(spanshade_span, Span, dp);
static_assert(sizeof(spanshade_span_job) == sizeof(SpanJob));
SPANSHADE_SAME_FIELD(spanshade_span_job, SpanJob, span);
SPANSHADE_SAME_FIELD(spanshade_span_job, SpanJob, intensity);
SPANSHADE_SAME_FIELD(spanshade_span_job, SpanJob, rgba);
static_assert(sizeof(spanshade_triangle) == sizeof(Triangle));
SPANSHADE_SAME_FIELD(spanshade_triangle, Triangle, x);
SPANSHADE_SAME_FIELD(spanshade_triangle, Triangle, y);
SPANSHADE_SAME_FIELD(spanshade_triangle, Triangle, normal);
SPANSHADE_SAME_FIELD(spanshade_triangle, Triangle, position);
static_assert(sizeof(spanshade_triangle_span) == sizeof(TriangleSpan));
SPANSHADE_SAME_FIELD(spanshade_triangle_span, TriangleSpan, x);
SPANSHADE_SAME_FIELD(spanshade_triangle_span, TriangleSpan, y);
SPANSHADE_SAME_FIELD(spanshade_triangle_span, TriangleSpan, count);
SPANSHADE_SAME_FIELD(spanshade_triangle_span, TriangleSpan, intensity);
SPANSHADE_SAME_FIELD(spanshade_triangle_span, TriangleSpan, rgba);
#undef SPANSHADE_SAME_FIELD

// The opaque handle is a Shader: the same size and alignment, so memcpy'ing the handle copies a valid Shader.
static_assert(sizeof(Shader) == SPANSHADE_SHADER_SIZE && kShaderSize == SPANSHADE_SHADER_SIZE,
              "spanshade_shader and Shader must have the same size (an ABI break)");
static_assert(alignof(Shader) == alignof(spanshade_shader));
static_assert(std::is_trivially_copyable_v<Shader> && std::is_trivially_copyable_v<ShadingSetup> &&
              std::is_trivially_copyable_v<Span> && std::is_trivially_copyable_v<SpanJob>);

template <class To, class From>
To copy_as(const From& from) noexcept {
  static_assert(sizeof(To) == sizeof(From));
  To to;
  std::memcpy(static_cast<void*>(&to), &from, sizeof(To));
  return to;
}

const Shader& shader_of(const spanshade_shader& s) noexcept {
  return *std::launder(reinterpret_cast<const Shader*>(s.opaque.bytes));
}

// The opaque queue holds a SpanQueue made by placement new; C never destroys it (its destructor only
// flushes, which the C contract leaves to spanshade_span_queue_flush).
static_assert(sizeof(SpanQueue) <= SPANSHADE_SPAN_QUEUE_SIZE, "grow SPANSHADE_SPAN_QUEUE_SIZE (an ABI break)");
static_assert(alignof(SpanQueue) <= alignof(spanshade_span_queue));

SpanQueue& queue_of(spanshade_span_queue& q) noexcept {
  return *std::launder(reinterpret_cast<SpanQueue*>(q.opaque.bytes));
}
const SpanQueue& queue_of(const spanshade_span_queue& q) noexcept {
  return *std::launder(reinterpret_cast<const SpanQueue*>(q.opaque.bytes));
}

// An int that is not a uint8_t value must not wrap into a valid enum.
bool is_u8(int v) noexcept { return v >= 0 && v <= 255; }

}  // namespace
}  // namespace spanshade

using namespace spanshade;

extern "C" {

void spanshade_setup_init(spanshade_setup* setup) {
  if (setup != nullptr) *setup = copy_as<spanshade_setup>(ShadingSetup{});
}

int spanshade_prepare(const spanshade_setup* setup, spanshade_shader* shader) {
  if (shader == nullptr) return int(Status::null_argument);
  Shader* out = new (shader->opaque.bytes) Shader{};  // unprepared until prepare() succeeds
  if (setup == nullptr) return int(Status::null_argument);
  return int(prepare(copy_as<ShadingSetup>(*setup), out));
}

int spanshade_shader_prepared(const spanshade_shader* shader) {
  return shader != nullptr && shader_prepared(shader_of(*shader)) ? 1 : 0;
}
int spanshade_shader_isa(const spanshade_shader* shader) {
  return int(shader != nullptr ? shader_isa(shader_of(*shader)) : Isa::best);
}
int spanshade_shader_method(const spanshade_shader* shader) {
  return int(shader != nullptr ? shader_method(shader_of(*shader)) : Method::exact);
}

spanshade_span spanshade_span_between(int32_t count, const float na[3], const float nb[3]) {
  return copy_as<spanshade_span>(span_between(count, na, nb));
}

int spanshade_shade_span(const spanshade_shader* shader, const spanshade_span* span, float* intensity, uint32_t* rgba) {
  if (shader == nullptr || span == nullptr) return int(Status::null_argument);
  return int(shade_span(shader_of(*shader), copy_as<Span>(*span), intensity, rgba));
}

int spanshade_shade_spans(const spanshade_shader* shader, const spanshade_span_job* jobs, int32_t n) {
  if (n <= 0) return int(Status::ok);
  if (shader == nullptr || jobs == nullptr) return int(Status::null_argument);
  if (!shader_prepared(shader_of(*shader))) return int(Status::bad_shader);
  // Counts first (the C++ call validates each chunk; the C contract is all or nothing for the whole call).
  for (int32_t k = 0; k < n; ++k) {
    if (jobs[k].span.count < 0 || jobs[k].span.count > kMaxSpanPixels) return int(Status::bad_count);
  }
  // Batches go through shade_spans() (which shares per-span work) via a small stack copy.
  constexpr int32_t kChunk = 64;
  SpanJob chunk[kChunk];
  for (int32_t first = 0; first < n; first += kChunk) {
    const int32_t m = n - first < kChunk ? n - first : kChunk;
    std::memcpy(static_cast<void*>(chunk), jobs + first, sizeof(SpanJob) * static_cast<std::size_t>(m));
    const Status s = shade_spans(shader_of(*shader), chunk, m);
    if (s != Status::ok) return int(s);
  }
  return int(Status::ok);
}

int spanshade_shade_triangle(const spanshade_shader* shader, const spanshade_triangle* triangle,
                             const spanshade_triangle_span* spans, int32_t n) {
  if (n <= 0) return int(Status::ok);
  if (shader == nullptr || triangle == nullptr || spans == nullptr) return int(Status::null_argument);
  if (!shader_prepared(shader_of(*shader))) return int(Status::bad_shader);
  // Counts first (the C++ call validates each chunk; the C contract is all or nothing for the whole call).
  for (int32_t k = 0; k < n; ++k) {
    if (spans[k].count < 0 || spans[k].count > kMaxSpanPixels) return int(Status::bad_count);
  }
  const Triangle tri = copy_as<Triangle>(*triangle);
  constexpr int32_t kChunk = 64;
  TriangleSpan chunk[kChunk];
  for (int32_t first = 0; first < n; first += kChunk) {
    const int32_t m = n - first < kChunk ? n - first : kChunk;
    std::memcpy(static_cast<void*>(chunk), spans + first, sizeof(TriangleSpan) * static_cast<std::size_t>(m));
    const Status s = shade_triangle(shader_of(*shader), tri, chunk, m);
    if (s != Status::ok) return int(s);
  }
  return int(Status::ok);
}

int spanshade_span_queue_init(spanshade_span_queue* queue, const spanshade_shader* shader) {
  if (queue == nullptr || shader == nullptr) return int(Status::null_argument);
  SpanQueue* q = new (queue->opaque.bytes) SpanQueue(shader_of(*shader));
  return int(q->flush());  // an empty queue's flush reports only the shader's state
}

int spanshade_span_queue_push(spanshade_span_queue* queue, const spanshade_span* span, float* intensity,
                              uint32_t* rgba) {
  if (queue == nullptr || span == nullptr) return int(Status::null_argument);
  return int(queue_of(*queue).push(copy_as<Span>(*span), intensity, rgba));
}

int spanshade_span_queue_flush(spanshade_span_queue* queue) {
  if (queue == nullptr) return int(Status::null_argument);
  return int(queue_of(*queue).flush());
}

int32_t spanshade_span_queue_size(const spanshade_span_queue* queue) {
  return queue == nullptr ? 0 : queue_of(*queue).size();
}

const char* spanshade_method_name(int method) {
  return is_u8(method) ? method_name(static_cast<Method>(method)) : "unknown";
}

int spanshade_method_from_name(const char* name, int* method) {
  Method m{};
  if (method == nullptr || !method_from_name(name, &m)) return 0;
  *method = int(m);
  return 1;
}

int spanshade_method_uses_tolerance(int method) {
  return is_u8(method) && method_uses_tolerance(static_cast<Method>(method)) ? 1 : 0;
}

const char* spanshade_pixel_format_name(int format) {
  return is_u8(format) ? pixel_format_name(static_cast<PixelFormat>(format)) : "unknown";
}
const char* spanshade_float_format_name(int float_format) {
  return is_u8(float_format) ? float_format_name(static_cast<FloatFormat>(float_format)) : "unknown";
}

const char* spanshade_isa_name(int isa) { return is_u8(isa) ? isa_name(static_cast<Isa>(isa)) : "unknown"; }

int spanshade_isa_from_name(const char* name, int* isa) {
  Isa i{};
  if (isa == nullptr || !isa_from_name(name, &i)) return 0;
  *isa = int(i);
  return 1;
}

int spanshade_isa_compiled(int isa) { return is_u8(isa) && isa_compiled(static_cast<Isa>(isa)) ? 1 : 0; }
int spanshade_isa_supported(int isa) { return is_u8(isa) && isa_supported(static_cast<Isa>(isa)) ? 1 : 0; }
int spanshade_default_isa(void) { return int(default_isa()); }
int spanshade_default_isa_status(void) { return int(default_isa_status()); }

const char* spanshade_status_message(int status) {
  return is_u8(status) ? status_message(static_cast<Status>(status)) : "unknown status";
}

}  // extern "C"
