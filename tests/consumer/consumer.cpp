// Embedding check from C++: prepare once, shade one span, check the result is sane, and the same span
// through a SpanQueue (installed header span_queue.h) gives the same pixels. Exit 0 on success.
#include <spanshade/span_queue.h>
#include <spanshade/spanshade.h>

#include <cstring>

#include <cstdio>

int main() {
  spanshade::ShadingSetup setup;
  setup.material.diffuse = 0.6f;
  setup.material.specular = 0.2f;
  setup.method = spanshade::Method::adaptive;
  spanshade::Shader shader;
  const spanshade::Status s = spanshade::prepare(setup, &shader);
  if (s != spanshade::Status::ok) {
    std::fprintf(stderr, "consumer_cxx: prepare: %s\n", spanshade::status_message(s));
    return 1;
  }
  const float na[3] = {-0.5f, 0.0f, 0.8f}, nb[3] = {0.5f, 0.1f, 0.8f};
  float intensity[64];
  std::uint32_t rgba[64];
  const spanshade::Span span = spanshade::span_between(64, na, nb);
  if (spanshade::shade_span(shader, span, intensity, rgba) != spanshade::Status::ok) return 1;
  // The middle of the span faces the light (+z): brightest there, never above 1.
  const float mid = intensity[32];
  if (!(mid > intensity[0] && mid > intensity[63] && mid < 1.0f)) {
    std::fprintf(stderr, "consumer_cxx: unexpected intensities %g %g %g\n", intensity[0], mid, intensity[63]);
    return 1;
  }
  float queued[64] = {};
  {
    spanshade::SpanQueue queue(shader);
    if (queue.push(span, queued, nullptr) != spanshade::Status::ok) return 1;
  }  // the destructor flushes
  if (std::memcmp(queued, intensity, sizeof queued) != 0) {
    std::fprintf(stderr, "consumer_cxx: the queued span differs from shade_span\n");
    return 1;
  }
  std::printf("consumer_cxx: isa %s, method %s, intensity[32] %.6f, rgba[32] %08x\n",
              spanshade::isa_name(spanshade::default_isa()), spanshade::method_name(setup.method), mid,
              static_cast<unsigned>(rgba[32]));
  return 0;
}
