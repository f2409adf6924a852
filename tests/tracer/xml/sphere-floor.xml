<?xml version="1.0" encoding="utf-8"?>
<!-- A red sphere above a grey floor, lit by two point lights. Written by hand
     in Mitsuba 3's documented scene format for tracer's import tests. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2, -7" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.6"/>
    </bsdf>

    <emitter type="point">
        <point name="position" x="3" y="5" z="-3"/>
        <rgb name="intensity" value="40, 36, 30"/>
    </emitter>
    <emitter type="point">
        <transform name="to_world">
            <translate x="-4" y="3" z="-2"/>
        </transform>
        <spectrum name="intensity" value="12"/>
    </emitter>

    <shape type="sphere">
        <point name="center" value="0, 1, 0"/>
        <float name="radius" value="1"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.2, 0.2"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="5"/>
        </transform>
        <ref id="grey"/>
    </shape>
</scene>
