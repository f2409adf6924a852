<?xml version="1.0" encoding="utf-8"?>
<!-- Named BSDFs used through <ref>, a two-sided card, a perfect mirror, a
     transformed rectangle and a spectrum-valued light, in the layout of Mitsuba 3's
     documentation examples; written for tracer's tests. -->
<scene version="3.0.0">
    <default name="spp" value="4"/>

    <bsdf type="twosided" id="card">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.6, 0.3"/>
        </bsdf>
    </bsdf>

    <bsdf type="conductor" id="mirror">
        <string name="material" value="none"/>
    </bsdf>

    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.5, -6" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="30"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <transform name="to_world">
            <translate x="1" y="4" z="-3"/>
        </transform>
        <spectrum name="intensity" value="30"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="2"/>
            <rotate x="1" angle="90"/>
            <translate y="-0.5"/>
        </transform>
        <ref id="card"/>
    </shape>

    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.7"/>
            <translate x="0.6" y="0.2"/>
        </transform>
        <ref id="mirror"/>
    </shape>
</scene>
