// Found through --include-dir (data/include).
#define PALETTE_RED vec3(1.0, 0.2, 0.2)
