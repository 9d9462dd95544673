// The OpenGL 4.5 core API, linked directly from glvnd's libOpenGL (OpenGL::OpenGL), which
// exports every core entry point: no loader library is needed.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
