<?xml version="1.0" encoding="utf-8"?>
<!-- Laid out as the small examples of Mitsuba 3's scene-format documentation
     (defaults first, then integrator, sensor, BSDFs, emitters, shapes), written
     for tracer's tests: override with `mitsuba -D spp=4 -D res=32` or
     `tracer render docs-style-first.xml -D spp=4 -D res=32`. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="48"/>

    <integrator type="direct"/>

    <sensor type="perspective">
        <string name="fov_axis" value="smaller"/>
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat target="0, 0, 0.5" origin="4, -5, 3" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" value="2, -3, 6"/>
        <rgb name="intensity" value="50, 45, 40"/>
    </emitter>

    <shape type="obj">
        <string name="filename" value="tetra.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.25, 0.7"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" value="-1.2, 0.4, 0.5"/>
        <float name="radius" value="0.5"/>
    </shape>
</scene>
