"""Resource limits, checked before anything is allocated.

Each is a fixed number so that a scene from someone else cannot exhaust the
machine; the error that refuses a scene names the limit.
"""

# 8192 x 8192: a 768 MiB float32 image plus masks, the most a 24 GiB CI box should hold.
MAX_IMAGE_PIXELS = 8192 * 8192
MAX_IMAGE_SIDE = 16384
# 128 x 128 strata: beyond this a Whitted image has long converged.
MAX_SPP = 16384
# Surfaces per path; each adds one mirror bounce. 64 exceeds any visible contribution of k < 1.
MAX_DEPTH = 64
# The per-pixel shadow mask holds one bit per light in a 32-bit word.
MAX_LIGHTS = 32
# Analytic primitives are tested one by one per ray (no BVH for them).
MAX_OBJECTS = 10_000
# Triangles per scene: about 100 bytes each keeps a full scene under 1 GB.
MAX_TRIANGLES = 5_000_000
# |coordinate| bound: far beyond a 1e6-unit view, and well inside double precision.
MAX_COORDINATE = 1e9
# Bytes of a scene file: a TOML scene is a few kB; meshes live in their own files.
MAX_SCENE_BYTES = 16 * 1024 * 1024
# A light's intensity and colour: with the distance floor of the core's spawn
# offset (1e-9 relative), 32 such lights through 64 mirror bounces stay below
# float32's largest value, so every accepted scene renders finite pixels.
MAX_INTENSITY = 1e12
MAX_LIGHT_COLOR = 1e3
# Bytes of a JSON file the report shows (a bench or hard-case table): a real one
# is tens of kB; 4 MiB leaves room for fifty times more and parses in a fraction of a second.
MAX_REPORT_INPUT_BYTES = 4 * 1024 * 1024
