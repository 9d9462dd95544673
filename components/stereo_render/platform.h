// Which EGL platform the renderer's OpenGL context is made on (gl_context.h makes it): a
// setting, plain data.
#pragma once

namespace lifeline::stereo_render {

enum class Platform {
  automatic,    // a GPU device if there is one, else surfaceless
  device,       // a hardware EGL device only
  surfaceless,  // Mesa's surfaceless platform only (software rendering on a CPU machine)
};

}  // namespace lifeline::stereo_render
