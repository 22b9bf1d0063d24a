// The colour filter's layers' parameters (ColourFilterPass): set as uniforms, which the vertex
// stage reads and hands on as flat inputs (HERD_FILTER_VERTEX) for the reason
// procedural_parameters.glsl gives. HERD_FILTER_LAYER_COUNT (≥ 1) is the number of layers the
// program applies; the uniforms keep room for all HERD_FILTER_LAYERS.
#define HERD_FILTER_LAYERS 8  // ColourFilterPass::max_layers
#ifndef HERD_FILTER_LAYER_COUNT
#define HERD_FILTER_LAYER_COUNT HERD_FILTER_LAYERS
#endif
#ifdef HERD_FILTER_VERTEX
uniform float u_contrast[HERD_FILTER_LAYERS];  // 0.40·lightness + 1
uniform float u_offset[HERD_FILTER_LAYERS];    // 0.5 + 0.25·lightness − 0.5·contrast
uniform float u_saturation[HERD_FILTER_LAYERS];
#ifdef HERD_SELECT
uniform vec4 u_select[HERD_FILTER_LAYERS];  // packed masks: a one-hot of layer i's channel
#endif
#define HERD_FILTER_IO flat out
#else
#define HERD_FILTER_IO flat in
#endif
HERD_FILTER_IO vec3 f_filter[HERD_FILTER_LAYER_COUNT];  // contrast, offset, saturation
#ifdef HERD_SELECT
HERD_FILTER_IO vec4 f_select[HERD_FILTER_LAYER_COUNT];
#endif
#undef HERD_FILTER_IO

#ifdef HERD_FILTER_VERTEX
void herd_forward_filter() {
  for (int i = 0; i < HERD_FILTER_LAYER_COUNT; ++i) {
    f_filter[i] = vec3(u_contrast[i], u_offset[i], u_saturation[i]);
#ifdef HERD_SELECT
    f_select[i] = u_select[i];
#endif
  }
}
#endif
