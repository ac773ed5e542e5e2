<scene version="3.0.0">
    <default name="spp" value="4"/>
    <include filename="inc.xml"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/><string name="fov_axis" value="smaller"/>
        <transform name="to_world"><lookat origin="0, 1, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/>
            <rfilter type="tent"/></film>
    </sensor>
    <bsdf type="twosided" id="white"><bsdf type="diffuse">
        <spectrum name="reflectance" value="400:0.7, 700:0.8"/></bsdf></bsdf>
    <shape type="obj"><string name="filename" value="m.obj"/><ref id="white"/>
        <boolean name="face_normals" value="true"/></shape>
    <shape type="ply"><string name="filename" value="m.ply"/>
        <bsdf type="roughconductor"><string name="material" value="Au"/>
            <float name="alpha" value="0.2"/></bsdf></shape>
    <shape type="sphere"><float name="radius" value="0.5"/>
        <bsdf type="dielectric"><string name="int_ior" value="water"/></bsdf></shape>
    <shape type="cube"><bsdf type="plastic"/></shape>
    <shape type="disk"><ref id="lamp"/></shape>
    <shape type="rectangle"><transform name="to_world"><translate y="2"/><rotate x="1" angle="90"/>
        <scale value="0.5"/></transform>
        <emitter type="area"><spectrum name="radiance" value="400:0, 500:8, 600:15.6, 700:18.4"/></emitter>
    </shape>
    <emitter type="point"><point name="position" value="0, 3, 0"/><rgb name="intensity" value="5"/></emitter>
    <emitter type="spot"><float name="cutoff_angle" value="30"/></emitter>
    <emitter type="directional"><vector name="direction" value="0, -1, 0"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>

<!--candela-fuzz-include-->
<scene version="3.0.0">
    <emitter type="area" id="lamp"><rgb name="radiance" value="2"/></emitter>
</scene>
