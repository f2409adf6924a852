<?xml version="1.0"?>
<!-- Mirrors, a blend, a two-sided card, a cylinder, a disk and an OBJ mesh moved by
     to_world; materials come from an included file. fov is given along y. -->
<scene version="3.0.0">
    <include filename="parts/materials.xml"/>

    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="1, 3, -8" target="0, 1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="16"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="80"/>
            <integer name="height" value="60"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" value="2, 6, -4"/>
        <rgb name="intensity" value="60"/>
    </emitter>

    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.8"/>
            <translate x="-1.5" y="0.8" z="0.5"/>
        </transform>
        <ref id="mirror"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0.6" z="-0.5"/>
        <float name="radius" value="0.6"/>
        <ref id="glossy_green"/>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="2.5, 0, 1"/>
        <point name="p1" value="2.5, 2, 1"/>
        <float name="radius" value="0.3"/>
        <bsdf type="diffuse"/>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale x="4" y="4" z="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="paper"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="tetra.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="1.2"/>
            <rotate y="1" angle="30"/>
            <translate x="0" y="0.01" z="2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.3, 0.8"/>
        </bsdf>
    </shape>
</scene>
