// Python bindings of the core: the only file that includes nanobind. It copies
// numpy arrays into the core's scene, runs jobs without the GIL and hands the
// outputs back as numpy arrays.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <stdexcept>

#include "queries.h"
#include "render.h"

namespace nb = nanobind;
using namespace tracer;

using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using IntRows = nb::ndarray<const int32_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

namespace {

Vec3 vec_at(const Rows &a, size_t row, size_t col) {
    return {a(row, col), a(row, col + 1), a(row, col + 2)};
}

void require_columns(const Rows &a, size_t cols, const char *name) {
    if (a.shape(1) != cols) throw std::invalid_argument(std::string(name) + ": wrong column count");
}

void add_info(std::vector<PrimInfo> &dst, const IntRows &info, size_t rows) {
    if (info.shape(0) != rows) throw std::invalid_argument("info rows do not match primitives");
    for (size_t i = 0; i < rows; ++i) dst.push_back({info(i, 0), info(i, 1)});
}

Scene make_scene(Rows spheres, IntRows sphere_info, Rows planes, IntRows plane_info, Rows icyl,
                 IntRows icyl_info, Rows fcyl, IntRows fcyl_info, Rows vertices,
                 IntRows tri_indices, IntRows groups, bool tutorial, int offset, Rows materials,
                 Rows lights, Rows camera, Rows settings, const Faults &faults) {
    Scene s;
    require_columns(spheres, 4, "spheres");
    for (size_t i = 0; i < spheres.shape(0); ++i)
        s.spheres.push_back(Sphere::at(vec_at(spheres, i, 0), spheres(i, 3)));
    add_info(s.info[kSphere], sphere_info, spheres.shape(0));
    require_columns(planes, 4, "planes");
    for (size_t i = 0; i < planes.shape(0); ++i)
        s.planes.push_back(Plane::from_coefficients(vec_at(planes, i, 0), planes(i, 3)));
    add_info(s.info[kPlane], plane_info, planes.shape(0));
    require_columns(icyl, 5, "infinite cylinders");
    for (size_t i = 0; i < icyl.shape(0); ++i) {
        int axis = int(icyl(i, 4));
        if (faults.wrong_cylinder_axis) axis = (axis + 1) % 3;
        s.infinite_cylinders.push_back({vec_at(icyl, i, 0), icyl(i, 3), axis});
    }
    add_info(s.info[kCylinderInfinite], icyl_info, icyl.shape(0));
    require_columns(fcyl, 8, "finite cylinders");
    for (size_t i = 0; i < fcyl.shape(0); ++i) {
        s.finite_cylinders.push_back(FiniteCylinder::between(vec_at(fcyl, i, 0), vec_at(fcyl, i, 3),
                                                             fcyl(i, 6), fcyl(i, 7) != 0.0));
    }
    add_info(s.info[kCylinderFinite], fcyl_info, fcyl.shape(0));
    require_columns(vertices, 3, "vertices");
    for (size_t i = 0; i < vertices.shape(0); ++i)
        s.triangles.vertices.push_back(vec_at(vertices, i, 0));
    if (tri_indices.shape(1) != 4) throw std::invalid_argument("triangles: wrong column count");
    for (size_t i = 0; i < tri_indices.shape(0); ++i) {
        for (int c = 0; c < 3; ++c) {
            int32_t v = tri_indices(i, c);
            if (v < 0 || size_t(v) >= vertices.shape(0))
                throw std::invalid_argument("triangle vertex index out of range");
            s.triangles.indices.push_back(v);
        }
        int32_t g = tri_indices(i, 3);
        if (g < 0 || size_t(g) >= groups.shape(0))
            throw std::invalid_argument("triangle group out of range");
        s.triangles.group.push_back(g);
    }
    if (groups.shape(1) != 3) throw std::invalid_argument("groups: wrong column count");
    for (size_t i = 0; i < groups.shape(0); ++i)
        s.triangles.groups.push_back(TriangleGroup{groups(i, 0), groups(i, 1), groups(i, 2)});
    if (offset < 0 || offset > int(Offset::kSkipSelf)) throw std::invalid_argument("bad offset");
    s.numerics = {tutorial, Offset(offset)};
    s.triangle_test = tutorial ? TriangleTest::kTutorial : TriangleTest::kWatertight;
    require_columns(materials, 8, "materials");
    for (size_t i = 0; i < materials.shape(0); ++i)
        s.materials.push_back({vec_at(materials, i, 0), materials(i, 3), vec_at(materials, i, 4),
                               materials(i, 7) != 0.0});
    require_columns(lights, 6, "lights");
    if (lights.shape(0) > size_t(kMaxLights))
        throw std::invalid_argument("at most " + std::to_string(kMaxLights) + " lights");
    for (size_t i = 0; i < lights.shape(0); ++i)
        s.lights.push_back({vec_at(lights, i, 0), vec_at(lights, i, 3) * faults.light_scale});
    require_columns(camera, 12, "camera");
    s.camera = Camera::look_at(vec_at(camera, 0, 0), vec_at(camera, 0, 3), vec_at(camera, 0, 6),
                               camera(0, 9), int(camera(0, 10)), int(camera(0, 11)));
    require_columns(settings, 14, "settings");
    s.settings.spp = int(settings(0, 0));
    s.settings.max_depth = int(settings(0, 1));
    s.settings.background = vec_at(settings, 0, 2);
    s.settings.inverse_square = settings(0, 5) != 0.0;
    s.settings.seed = uint64_t(settings(0, 6));
    s.settings.adaptive = settings(0, 7) != 0.0;
    s.settings.shadow_rays = settings(0, 8) != 0.0;
    s.settings.virtual_dispatch = settings(0, 9) != 0.0;
    s.settings.triangles_behind_facets = settings(0, 10) != 0.0;
    s.settings.direction_grids = settings(0, 11) != 0.0;
    s.settings.specification = settings(0, 12) != 0.0;
    s.settings.primitive_bvh_min = int(settings(0, 13));
    s.faults = faults;
    s.faults.light_scale = 1.0;  // already applied to the lights above
    {
        // The acceleration structures take seconds on big scenes: other Python
        // threads run meanwhile.
        nb::gil_scoped_release release;
        s.bvh.build(s.triangles);
        s.build_direction_grids();
        s.build_primitive_bvhs();
    }
    return s;
}

// A numpy array that takes over the buffer (no copy): the capsule owns it.
template <typename T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T> &&v, std::initializer_list<size_t> shape) {
    auto *owned = new std::vector<T>(std::move(v));
    nb::capsule owner(owned, [](void *p) noexcept { delete static_cast<std::vector<T> *>(p); });
    return nb::ndarray<nb::numpy, T>(owned->data(), shape, owner);
}
template <typename T>
nb::ndarray<nb::numpy, T> to_numpy(ZeroBuffer<T> &&v, std::initializer_list<size_t> shape) {
    T *owned = v.release();
    nb::capsule owner(owned, [](void *p) noexcept { std::free(p); });
    return nb::ndarray<nb::numpy, T>(owned, shape, owner);
}

// Answers a batch of rays: nearest t (inf on a miss), object (-1), kind (-1), normal.
nb::tuple intersect_batch(const Scene &scene, Rows origins, Rows directions) {
    size_t n = origins.shape(0);
    if (origins.shape(1) != 3 || directions.shape(1) != 3 || directions.shape(0) != n)
        throw std::invalid_argument("origins and directions must both be (N, 3)");
    std::vector<double> t(n), normal(3 * n);
    std::vector<int32_t> object(n), kind(n);
    {
        nb::gil_scoped_release release;
        for (size_t i = 0; i < n; ++i) {
            Ray ray{vec_at(origins, i, 0), vec_at(directions, i, 0)};
            double th;
            PrimRef hit;
            Vec3 nrm{0, 0, 0};
            if (scene.intersect(ray, Interval{0.0, kInfinity}, th, hit)) {
                nrm = scene.normal(hit, scene.project(hit, ray.at(th)));
                object[i] = scene.info_of(hit).object, kind[i] = hit.kind, t[i] = th;
            } else {
                object[i] = -1, kind[i] = -1, t[i] = kInfinity;
            }
            normal[3 * i] = nrm.x, normal[3 * i + 1] = nrm.y, normal[3 * i + 2] = nrm.z;
        }
    }
    return nb::make_tuple(to_numpy(std::move(t), {n}), to_numpy(std::move(object), {n}),
                          to_numpy(std::move(kind), {n}), to_numpy(std::move(normal), {n, 3}));
}

// Runs `query(ray, row)` over N rays without the GIL; returns an int32 (N,) array.
template <typename Query>
nb::ndarray<nb::numpy, int32_t> batch(Rows origins, Rows directions, Query query) {
    size_t n = origins.shape(0);
    if (origins.shape(1) != 3 || directions.shape(1) != 3 || directions.shape(0) != n)
        throw std::invalid_argument("origins and directions must both be (N, 3)");
    std::vector<int32_t> out(n);
    {
        nb::gil_scoped_release release;
        for (size_t i = 0; i < n; ++i)
            out[i] = query(Ray{vec_at(origins, i, 0), vec_at(directions, i, 0)}, i);
    }
    return to_numpy(std::move(out), {n});
}

nb::tuple names(const char *const *list, int count) {
    nb::list out;
    for (int i = 0; i < count; ++i) out.append(nb::str(list[i]));
    return nb::tuple(out);
}

}  // namespace

NB_MODULE(_core, m) {
    m.doc() = "C++ core of the Whitted tracer";
    // The core's constants, read by the Python package rather than copied there.
    m.attr("MAX_LIGHTS") = kMaxLights;
    m.attr("PRIMITIVE_BVH_MIN") = kPrimitiveBvhMin;
    m.attr("GRID_MAX_PRIMITIVES") = DirectionGrid::kMaxPrimitives;
    m.attr("MIRROR_GRID_MAX_PLANES") = Scene::kMaxMirrorGrids;
    m.attr("KINDS") = names(kKindNames, kKindCount);
    m.attr("DECISIONS") = names(kDecisionNames, kDecisionCount);
    nb::class_<Faults>(m, "Faults")
        .def(nb::init<>())
        .def_rw("flip_winding", &Faults::flip_winding)
        .def_rw("no_inverse_square", &Faults::no_inverse_square)
        .def_rw("half_pixel_camera", &Faults::half_pixel_camera)
        .def_rw("shadow_ignores_kind", &Faults::shadow_ignores_kind)
        .def_rw("wrong_cylinder_axis", &Faults::wrong_cylinder_axis)
        .def_rw("unmirrored_reflection", &Faults::unmirrored_reflection)
        .def_rw("light_scale", &Faults::light_scale);
    nb::class_<Scene>(m, "Scene");
    m.def("make_scene", &make_scene);
    // How scenes built now test a BVH node's four boxes (BvhTree::avx_available).
    m.def("box_test", [] { return BvhTree::box_test(BvhTree::avx_available()); });
    m.def("intersect", &intersect_batch);
    m.def("shadow_query", [](const Scene &scene, Rows origins, Rows directions, Rows lights) {
        if (lights.shape(0) != origins.shape(0) || lights.shape(1) != 3)
            throw std::invalid_argument("lights must be (N, 3) like the rays");
        return batch(origins, directions, [&](const Ray &ray, size_t i) {
            return shadow_query(scene, ray, vec_at(lights, i, 0));
        });
    });
    m.def("bounce_query", [](const Scene &scene, Rows origins, Rows directions, int max_bounces) {
        return batch(origins, directions,
                     [&](const Ray &ray, size_t) { return bounce_query(scene, ray, max_bounces); });
    });
    m.def("stats", [](const Scene &s) {
        nb::dict d;
        d["spheres"] = s.spheres.size();
        d["planes"] = s.planes.size();
        d["infinite_cylinders"] = s.infinite_cylinders.size();
        d["finite_cylinders"] = s.finite_cylinders.size();
        d["triangles"] = s.triangles.size();
        d["vertices"] = s.triangles.vertices.size();
        d["bvh_nodes"] = s.bvh.node_count();
        d["bvh_bytes"] = s.bvh.bytes();
        d["bvh_shape"] = s.bvh.shape_digest();
        d["bvh_box_test"] = BvhTree::box_test(s.bvh.avx());
        d["sphere_bvh_nodes"] = s.sphere_bvh.node_count();
        d["cylinder_bvh_nodes"] = s.cylinder_bvh.node_count();
        d["triangle_bytes"] =
            (s.triangles.vertices.size() + s.triangles.normals.size()) * sizeof(Vec3) +
            (s.triangles.indices.size() + s.triangles.group.size()) * 4;
        d["lights"] = s.lights.size();
        return d;
    });

    nb::class_<RenderJob>(m, "RenderJob")
        .def(nb::init<Scene, int>())
        .def("start", &RenderJob::start)
        .def("wait", &RenderJob::wait, nb::call_guard<nb::gil_scoped_release>())
        .def("cancel", &RenderJob::cancel)
        .def("cancelled", &RenderJob::cancelled)
        .def("progress", &RenderJob::progress)
        // The outputs move into the arrays (a 640 x 480 render's 8 MB are not
        // copied), so they can be taken once, after wait() has returned true.
        .def("outputs", [](RenderJob &job) {
            size_t h = job.scene().camera.height, w = job.scene().camera.width;
            RenderOutput o = job.take_output();
            return nb::make_tuple(
                to_numpy(std::move(o.image), {h, w, 3}), to_numpy(std::move(o.object), {h, w}),
                to_numpy(std::move(o.kinds), {h, w}), to_numpy(std::move(o.shadowed), {h, w}),
                to_numpy(std::move(o.reflected), {h, w}), to_numpy(std::move(o.samples), {h, w}),
                to_numpy(std::move(o.rays), {h, w}), to_numpy(std::move(o.decision), {h, w}));
        });
}
