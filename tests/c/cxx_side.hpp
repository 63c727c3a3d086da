/* The C++ side of the C API test: the same shading through the C++ API, set up independently. */
#ifndef SPANSHADE_TESTS_C_CXX_SIDE_H
#define SPANSHADE_TESTS_C_CXX_SIDE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The material and lights both sides use; `specular` selects the specular material. */
#define CASE_AMBIENT 0.05f
#define CASE_DIFFUSE 0.6f
#define CASE_SPECULAR 0.3f
#define CASE_EXPONENT 24.0f
#define CASE_TOLERANCE 0.25f

/* Shades through spanshade::prepare + shade_span with ShadingSetup{} defaults plus the CASE_* material,
 * two lights (+z and (1, 1, 2)) and the given method and ISA. Returns the spanshade::Status as int. */
int cxx_shade(int method, int isa, int specular, int32_t count, const float n0[3], const float dn[3], float* intensity,
              uint32_t* rgba);

/* A positional scene through the C++ API: the CASE_* specular material, a point light at (1, 2, 3) attenuated by
 * {1, 0.1, 0.02}, a spot light at (-1, 1, 2) aimed at -z with a 30 deg cone and exponent 2, and a local viewer
 * at (0, 0, 1). Returns the spanshade::Status as int. */
int cxx_shade_positional(int method, int isa, int32_t count, const float n0[3], const float dn[3], const float p0[4],
                         const float dp[4], float* intensity, uint32_t* rgba);

/* spanshade::status_message(status) through the C++ API. */
const char* cxx_status_message(int status);

#ifdef __cplusplus
}
#endif

#endif
