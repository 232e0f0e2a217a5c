# The GL2 path (gl2_renderer.h): the paper's OpenGL 2 renderer, for relume-bench.
