/* Embedding check from C99: the same span as consumer.cpp through the C API, then through a span queue.
 * Exit 0 on success. */
#include <spanshade/spanshade_c.h>

#include <stdio.h>
#include <string.h>

int main(void) {
  spanshade_setup setup;
  spanshade_shader shader;
  spanshade_span span;
  const float na[3] = {-0.5f, 0.0f, 0.8f}, nb[3] = {0.5f, 0.1f, 0.8f};
  float intensity[64], queued[64];
  uint32_t rgba[64];
  spanshade_span_queue queue;
  int s;
  spanshade_setup_init(&setup);
  setup.material.diffuse = 0.6f;
  setup.material.specular = 0.2f;
  setup.method = SPANSHADE_METHOD_ADAPTIVE;
  s = spanshade_prepare(&setup, &shader);
  if (s != SPANSHADE_STATUS_OK) {
    fprintf(stderr, "consumer_c: prepare: %s\n", spanshade_status_message(s));
    return 1;
  }
  span = spanshade_span_between(64, na, nb);
  if (spanshade_shade_span(&shader, &span, intensity, rgba) != SPANSHADE_STATUS_OK) return 1;
  if (!(intensity[32] > intensity[0] && intensity[32] > intensity[63] && intensity[32] < 1.0f)) {
    fprintf(stderr, "consumer_c: unexpected intensities %g %g %g\n", intensity[0], intensity[32], intensity[63]);
    return 1;
  }
  memset(queued, 0, sizeof queued);
  if (spanshade_span_queue_init(&queue, &shader) != SPANSHADE_STATUS_OK ||
      spanshade_span_queue_push(&queue, &span, queued, NULL) != SPANSHADE_STATUS_OK ||
      spanshade_span_queue_flush(&queue) != SPANSHADE_STATUS_OK || memcmp(queued, intensity, sizeof queued) != 0) {
    fprintf(stderr, "consumer_c: the queued span differs from shade_span\n");
    return 1;
  }
  printf("consumer_c: isa %s, method %s, intensity[32] %.6f, rgba[32] %08x\n",
         spanshade_isa_name(spanshade_default_isa()), spanshade_method_name(setup.method), intensity[32],
         (unsigned)rgba[32]);
  return 0;
}
