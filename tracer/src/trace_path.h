// The model, one camera ray at a time, as docs/scene-format.md states it. It is the
// specification: trace_paths (integrator.cpp), with its lanes, grids, blocker
// caches and skipped shadow rays, must give the same bytes (tests/golden).
#pragma once

#include "integrator.h"

namespace tracer {

// The radiance of `camera_ray` and what the masks record of it; PathRecord's
// signature stays 0 (adaptive sampling traces through trace_paths only).
PathRecord trace_path(const Scene &scene, const Ray &camera_ray);

}  // namespace tracer
