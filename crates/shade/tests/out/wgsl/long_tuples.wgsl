struct LongTuplesOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
}

fn long_tuples(p: vec3<f32>) -> LongTuplesOutput {
    let _v4 = (p.z * 0.5f);
    let _v5 = (p.y * 0.5f);
    let _v6 = (p.x * 0.5f);
    let _v7 = min(p.x, _v5);
    let _v8 = min(p.y, _v6);
    let _v9 = min(p.z, _v6);
    let _v10 = min(_v4, _v5);
    let _v11 = min(_v5, _v4);
    let _v12 = min(_v6, p.z);
    let _v13 = min(_v6, p.y);
    let _v14 = min(_v5, p.x);
    let _v15 = (p.x * _v5);
    let _v16 = (p.y * _v6);
    let _v17 = (_v15 + _v16);
    let _v18 = (p.z * _v6);
    let _v19 = (_v17 + _v18);
    let _v20 = (_v4 * _v5);
    let _v21 = (_v19 + _v20);
    let _v22 = (_v20 + _v21);
    let _v23 = (_v18 + _v22);
    let _v24 = (_v16 + _v23);
    let _v25 = (_v15 + _v24);
    let _v26 = (p.x + p.y);
    let _v27 = (p.z + _v26);
    let _v28 = (_v4 + _v27);
    let _v29 = (_v5 + _v28);
    let _v30 = (_v6 + _v29);
    let _v31 = (_v6 + _v30);
    let _v32 = (_v5 + _v31);
    let _v33 = (_v5 + _v32);
    let _v34 = (_v6 + _v33);
    let _v35 = (_v6 + _v34);
    let _v36 = (_v5 + _v35);
    let _v37 = (_v4 + _v36);
    let _v38 = (p.z + _v37);
    let _v39 = (p.y + _v38);
    let _v40 = (p.x + _v39);
    let _v41 = (_v4 + _v40);
    let _v42 = (_v4 + _v41);
    let _v43 = (_v4 + _v42);
    let _v44 = (_v4 + _v43);
    let _v45 = (_v4 + _v44);
    let _v46 = (_v4 + _v45);
    let _v47 = (_v4 + _v46);
    let _v48 = (_v4 + _v47);
    let _v49 = (_v7 + _v48);
    let _v50 = (_v8 + _v49);
    let _v51 = (_v9 + _v50);
    let _v52 = (_v10 + _v51);
    let _v53 = (_v11 + _v52);
    let _v54 = (_v12 + _v53);
    let _v55 = (_v13 + _v54);
    let _v56 = (_v14 + _v55);
    let _v57 = (p.x * p.x);
    let _v58 = (p.y * p.y);
    let _v59 = (_v57 + _v58);
    let _v60 = (p.z * p.z);
    let _v61 = (_v59 + _v60);
    let _v62 = (_v4 * _v4);
    let _v63 = (_v61 + _v62);
    let _v64 = (_v5 * _v5);
    let _v65 = (_v63 + _v64);
    let _v66 = sqrt(_v65);
    let _v67 = (_v6 + _v6);
    let _v68 = (_v5 + _v67);
    let _v69 = (_v5 + _v68);
    let _v70 = (_v6 + _v69);
    let _v71 = (_v6 + _v70);
    let _v72 = (_v5 + _v71);
    let _v73 = (_v4 + _v72);
    let _v74 = (p.z + _v73);
    let _v75 = (p.y + _v74);
    let _v76 = (p.x + _v75);
    let _v77 = (_v4 + _v76);
    let _v78 = (_v4 + _v77);
    let _v79 = (_v4 + _v78);
    let _v80 = (_v4 + _v79);
    let _v81 = (_v4 + _v80);
    let _v82 = (_v4 + _v81);
    let _v83 = (_v4 + _v82);
    let _v84 = (_v4 + _v83);
    let _v85 = (_v7 + _v84);
    let _v86 = (_v8 + _v85);
    let _v87 = (_v9 + _v86);
    let _v88 = (_v10 + _v87);
    let _v89 = (_v11 + _v88);
    let _v90 = (_v12 + _v89);
    let _v91 = (_v13 + _v90);
    let _v92 = (_v14 + _v91);
    let _v93 = (p.y - _v6);
    let _v95 = sqrt(_v61);
    let _v96 = (1.0f / _v95);
    let _v97 = (p.z * _v96);
    let _v98 = abs(p.x);
    let _v99 = abs(p.y);
    let _v100 = abs(p.z);
    let _v101 = (p.x - _v98);
    let _v102 = (p.y - _v99);
    let _v103 = (p.z - _v100);
    let _v104 = (p.x * _v101);
    let _v105 = (p.y * _v102);
    let _v106 = (_v104 + _v105);
    let _v107 = (p.z * _v103);
    let _v108 = (_v106 + _v107);
    return LongTuplesOutput(_v25, _v56, _v66, _v92, _v93, _v97, _v108);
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
    let r = long_tuples(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 7u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
}
