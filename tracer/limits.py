"""Resource limits, checked before anything is allocated.

Each is a fixed number so that a scene from someone else cannot exhaust the
machine; the error that refuses a scene names the limit.
"""

from . import _core

# 8192 x 8192: a 768 MiB float32 image plus masks, the most a 24 GiB CI box should hold.
# They bound the images `read_image` decodes too, checked from the file's header.
MAX_IMAGE_PIXELS = 8192 * 8192
MAX_IMAGE_SIDE = 16384
# 128 x 128 strata: beyond this a Whitted image has long converged.
MAX_SPP = 16384
# Surfaces per path; each adds one mirror bounce. 64 exceeds any visible contribution of k < 1.
MAX_DEPTH = 64
# The per-pixel shadow mask holds one bit per light in a 32-bit word (scene.h kMaxLights).
MAX_LIGHTS: int = _core.MAX_LIGHTS
# Analytic primitives are tested one by one per ray (no BVH for them).
MAX_OBJECTS = 10_000
# Triangles per scene: about 100 bytes each keeps a full scene under 1 GB.
MAX_TRIANGLES = 5_000_000
# |coordinate| bound: far beyond a 1e6-unit view, and well inside double precision.
MAX_COORDINATE = 1e9
# Bytes of a scene file: a TOML scene is a few kB and 10,000 objects about 2 MB; meshes
# live in their own files. tomllib parses about 400 KB/s, so this is seconds, not minutes.
MAX_SCENE_BYTES = 4 * 1024 * 1024
# A light's intensity and colour: with the distance floor of the core's spawn
# offset (1e-9 relative), 32 such lights through 64 mirror bounces stay below
# float32's largest value, so every accepted scene renders finite pixels.
MAX_INTENSITY = 1e12
MAX_LIGHT_COLOR = 1e3
# Bytes of a JSON file the report shows (a bench or hard-case table): a real one
# is tens of kB; 4 MiB leaves room for fifty times more and parses in a fraction of a second.
MAX_REPORT_INPUT_BYTES = 4 * 1024 * 1024

# ---- what the TOML parser is handed (tracer.toml_bounds), checked before it parses ----
# Arrays and inline tables open inside one another: tomllib recurses twice per level and
# overflows Python's stack near 500; a scene needs 3 (a triangle's vertices in [[objects]]).
MAX_TOML_NESTING = 16
# Dotted parts of one key (``a.b.c = 1`` has 3): tomllib's work and memory grow with the
# square of a key's parts (120 KB of one dotted key took 53 s and 8 GB), and each part of a
# header makes a table; the format's longest key has 3 (``materials.NAME.color``).
MAX_TOML_KEY_PARTS = 4
# Characters on one line: a scene's longest line is a triangle's 9 coordinates (~250);
# together with MAX_TOML_KEY_PARTS it bounds a dotted key's length.
MAX_TOML_LINE_CHARS = 4096
# Keys (``=`` signs and table headers): MAX_OBJECTS capped cylinders take 8 each (header,
# type, p0, p1, radius, caps, material), with room for the rest. Within these bounds the
# slowest 4 MiB measured (100,000 headers of 4 parts; an array of 2M integers) parse in
# about 11 s and 430 MB on a loaded 2-core machine.
MAX_TOML_KEYS = 100_000

# ---- meshes (tracer.mesh_io), checked from headers or while streaming ----
# Vertices per scene: a closed mesh has about half as many vertices as triangles, so this
# covers MAX_TRIANGLES of shared vertices (or 1.6M of unshared triangle soup); 24 bytes
# each in float64, 120 MB at the limit (10M OBJ ``v`` lines took 2 GB before it).
MAX_VERTICES = 5_000_000
# Bytes of one mesh file: the vertex and triangle limits as OBJ with normals and texture
# coordinates (5M each of v, vn, vt and f lines) take about 700 MB; beyond this a file
# holds mostly what is never used (comments, other elements), and reading it is minutes.
MAX_MESH_BYTES = 1 << 30
# Characters on one OBJ line or PLY header line: a polygon of a thousand corners fits; a
# file with no newline is never read whole into one string.
MAX_MESH_LINE_CHARS = 65_536
# Lines of a PLY header: a header is a few lines (one per element and property).
MAX_PLY_HEADER_LINES = 10_000

# ---- directions and the camera ----
# Shortest direction vector (a plane's normal, the camera's up): its squared length, 1e-200
# here, stays a normal double, so normalising it by sqrt(n . n) cannot underflow to zero.
MIN_VECTOR_LENGTH = 1e-100
# Smallest field of view, degrees: across the widest image (MAX_IMAGE_SIDE pixels) two
# neighbouring pixels' rays then still differ by 1e-9 in direction, the core's relative
# offset scale; narrower, the image is no longer a view of distinct directions (and at
# 5e-324 the tangent underflows to zero).
MIN_FOV_DEGREES = 1e-3

# ---- Mitsuba XML scenes (tracer.xml_tree, tracer.mitsuba_xml) ----
# Elements of one XML scene with its includes: a shape with a BSDF and a transform takes
# about 10, so MAX_OBJECTS of them fit with room; parsed nodes cost ~0.5 kB each (100 MB).
MAX_XML_ELEMENTS = 200_000
# Elements open inside one another: a scene needs 6 (scene, shape, twosided, blendbsdf,
# bsdf, rgb); expat itself has no limit and each level costs a Python frame here.
MAX_XML_DEPTH = 32
# Files an <include> may open in all, and includes open inside one another: a real scene
# splits into a handful; a cycle (a file including itself) stops at the depth.
MAX_XML_INCLUDES = 256
MAX_XML_INCLUDE_DEPTH = 8
