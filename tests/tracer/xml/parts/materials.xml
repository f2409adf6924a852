<?xml version="1.0"?>
<!-- Materials shared by the import tests, included by mirrors.xml. -->
<scene version="3.0.0">
    <bsdf type="twosided" id="paper">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.7, 0.5"/>
        </bsdf>
    </bsdf>
    <bsdf type="conductor" id="mirror">
        <rgb name="specular_reflectance" value="0.9, 0.9, 1.0"/>
    </bsdf>
    <bsdf type="blendbsdf" id="glossy_green">
        <float name="weight" value="0.25"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.1, 0.7, 0.2"/>
        </bsdf>
        <bsdf type="conductor"/>
    </bsdf>
</scene>
