// The per-draw parameters a pass's vertex stage hands on as flat inputs: a procedural mask's
// (HERD_PROCEDURAL, procedural_parameters.glsl) or the colour filter's layers' (HERD_FILTER,
// filter_parameters.glsl), or none. Every vertex stage of the passes includes this and calls
// herd_forward_parameters().
#ifdef HERD_PROCEDURAL
#define HERD_PROCEDURAL_VERTEX
#include "procedural_parameters.glsl"
#endif
#ifdef HERD_FILTER
#define HERD_FILTER_VERTEX
#include "filter_parameters.glsl"
#endif

void herd_forward_parameters() {
#ifdef HERD_PROCEDURAL
  herd_forward_procedural();
#endif
#ifdef HERD_FILTER
  herd_forward_filter();
#endif
}
