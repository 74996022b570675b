struct LazyOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
}

fn lazy(p: vec3<f32>) -> LazyOutput {
    let _v3 = (p.x + p.y);
    let _v4 = bitcast<u32>(p.y);
    let _v6 = (p.x > 3.5f);
    var _v150: f32 = _v3;
    var _v151: u32 = _v4;
    if (_v6) {
        let _v40 = (p.x * 0.63661975f);
        let _v41 = (0.5f + _v40);
        let _v42 = floor(_v41);
        let _v43 = (1.5703125f * _v42);
        let _v44 = (p.x - _v43);
        let _v45 = (0.0004837513f * _v42);
        let _v46 = (_v44 - _v45);
        let _v47 = (7.54979e-8f * _v42);
        let _v48 = (_v46 - _v47);
        let _v49 = (_v48 * _v48);
        let _v50 = (_v48 * _v49);
        let _v51 = ((-0.00019515296f) * _v49);
        let _v52 = (0.008332161f + _v51);
        let _v53 = (_v49 * _v52);
        let _v54 = ((-0.16666655f) + _v53);
        let _v55 = (_v50 * _v54);
        let _v56 = (_v48 + _v55);
        let _v57 = (2.4433157e-5f * _v49);
        let _v58 = ((-0.0013887316f) + _v57);
        let _v59 = (_v49 * _v58);
        let _v60 = (0.041666646f + _v59);
        let _v61 = (_v49 * _v60);
        let _v62 = ((-0.5f) + _v61);
        let _v63 = (_v49 * _v62);
        let _v64 = (1.0f + _v63);
        let _v65 = bitcast<u32>(i32(_v42));
        let _v66 = (1u & _v65);
        let _v67 = (1u == _v66);
        let _v68 = select(_v56, _v64, _v67);
        let _v69 = (2u & _v65);
        let _v70 = (_v69 << 30u);
        let _v71 = bitcast<u32>(_v68);
        let _v72 = (_v70 ^ _v71);
        let _v73 = bitcast<f32>(_v72);
        let _v74 = (p.y * 0.63661975f);
        let _v75 = (0.5f + _v74);
        let _v76 = floor(_v75);
        let _v77 = (1.5703125f * _v76);
        let _v78 = (p.y - _v77);
        let _v79 = (0.0004837513f * _v76);
        let _v80 = (_v78 - _v79);
        let _v81 = (7.54979e-8f * _v76);
        let _v82 = (_v80 - _v81);
        let _v83 = (_v82 * _v82);
        let _v84 = (_v82 * _v83);
        let _v85 = ((-0.00019515296f) * _v83);
        let _v86 = (0.008332161f + _v85);
        let _v87 = (_v83 * _v86);
        let _v88 = ((-0.16666655f) + _v87);
        let _v89 = (_v84 * _v88);
        let _v90 = (_v82 + _v89);
        let _v91 = (2.4433157e-5f * _v83);
        let _v92 = ((-0.0013887316f) + _v91);
        let _v93 = (_v83 * _v92);
        let _v94 = (0.041666646f + _v93);
        let _v95 = (_v83 * _v94);
        let _v96 = ((-0.5f) + _v95);
        let _v97 = (_v83 * _v96);
        let _v98 = (1.0f + _v97);
        let _v99 = bitcast<u32>(i32(_v76));
        let _v100 = (1u + _v99);
        let _v101 = (1u & _v100);
        let _v102 = (1u == _v101);
        let _v103 = select(_v90, _v98, _v102);
        let _v104 = (2u & _v100);
        let _v105 = (_v104 << 30u);
        let _v106 = bitcast<u32>(_v103);
        let _v107 = (_v105 ^ _v106);
        let _v108 = bitcast<f32>(_v107);
        let _v109 = (_v73 * _v108);
        let _v110 = (p.z < (-3.0f));
        var _v146: f32 = _v109;
        if (_v110) {
            let _v111 = max(_v109, (-87.33f));
            let _v112 = min(_v111, 88.72f);
            let _v113 = (1.442695f * _v112);
            let _v114 = (0.5f + _v113);
            let _v115 = floor(_v114);
            let _v116 = (0.6933594f * _v115);
            let _v117 = (_v112 - _v116);
            let _v118 = ((-0.00021219444f) * _v115);
            let _v119 = (_v117 - _v118);
            let _v120 = (0.0001984127f * _v119);
            let _v121 = (0.0013888889f + _v120);
            let _v122 = (_v119 * _v121);
            let _v123 = (0.008333334f + _v122);
            let _v124 = (_v119 * _v123);
            let _v125 = (0.041666668f + _v124);
            let _v126 = (_v119 * _v125);
            let _v127 = (0.16666667f + _v126);
            let _v128 = (_v119 * _v127);
            let _v129 = (0.5f + _v128);
            let _v130 = (_v119 * _v129);
            let _v131 = (1.0f + _v130);
            let _v132 = (_v119 * _v131);
            let _v133 = (1.0f + _v132);
            let _v134 = bitcast<u32>(i32(_v115));
            let _v135 = (126u + _v134);
            let _v136 = (_v135 << 23u);
            let _v137 = bitcast<f32>(_v136);
            let _v138 = (2.0f * _v133);
            let _v139 = (_v137 * _v138);
            let _v140 = (_v109 < (-87.33f));
            let _v141 = select(_v139, 0.0f, _v140);
            let _v142 = (_v109 > 88.72f);
            let _v143 = select(_v141, bitcast<f32>(0x7f800000u), _v142);
            let _v144 = (_v109 != _v109);
            let _v145 = select(_v143, _v109, _v144);
            _v146 = _v145;
        }
        let _v147 = (p.z + _v146);
        let _v148 = (1000.0f * _v109);
        let _v149 = u32(_v148);
        _v150 = _v147;
        _v151 = _v149;
    }
    let _v153 = (p.x * 100.0f);
    let _v154 = bitcast<f32>(_v151);
    let _v155 = (p.x * _v150);
    return LazyOutput(_v150, _v154, p.y, _v153, _v155);
}

struct Params {
    origin: vec4<f32>,
    step_x: vec4<f32>,
    step_y: vec4<f32>,
    step_z: vec4<f32>,
    size: vec4<u32>,
    base: vec4<u32>,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> out_data: array<u32>;

@compute @workgroup_size(64, 1, 1)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x >= params.size.x || gid.y >= params.size.y || gid.z >= params.size.z) {
        return;
    }
    let g = gid + params.base.xyz;
    let pos = params.origin + f32(g.x) * params.step_x + f32(g.y) * params.step_y + f32(g.z) * params.step_z;
    let r = lazy(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 5u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
}
