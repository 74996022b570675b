struct IntegerOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
    o7: f32,
    o8: f32,
    o9: f32,
    o10: f32,
}

fn integer(p: vec3<f32>) -> IntegerOutput {
    let _v4 = (p.x * 1000.0f);
    let _v5 = floor(_v4);
    let _v6 = bitcast<u32>(i32(_v5));
    let _v7 = (p.y * 1000.0f);
    let _v8 = abs(_v7);
    let _v9 = u32(_v8);
    let _v10 = bitcast<u32>(p.z);
    let _v12 = (_v6 * 1664525u);
    let _v14 = (_v12 + 1013904223u);
    let _v15 = (_v9 * _v10);
    let _v16 = (_v14 + _v15);
    let _v17 = (_v10 * _v16);
    let _v18 = (_v9 + _v17);
    let _v19 = (_v16 * _v18);
    let _v20 = (_v10 + _v19);
    let _v22 = (_v16 >> 16u);
    let _v23 = (_v16 ^ _v22);
    let _v24 = f32(bitcast<i32>(_v6));
    let _v25 = f32(_v9);
    let _v26 = bitcast<f32>(_v23);
    let _v27 = (_v18 - _v20);
    let _v28 = bitcast<f32>(_v27);
    let _v30 = (_v20 & 65280u);
    let _v31 = (~_v16);
    let _v32 = (_v30 | _v31);
    let _v33 = bitcast<f32>(_v32);
    let _v35 = (_v18 << 7u);
    let _v37 = (_v20 >> 3u);
    let _v38 = (_v35 ^ _v37);
    let _v39 = bitcast<f32>(_v38);
    let _v41 = (_v23 >> 8u);
    let _v42 = f32(_v41);
    let _v44 = (_v42 * 5.9604645e-8f);
    let _v45 = (_v6 < _v9);
    let _v47 = (_v10 == 0u);
    let _v48 = (_v45 | _v47);
    let _v51 = select(0.0f, 1.0f, _v48);
    let _v53 = (_v23 < 2147483648u);
    let _v54 = select(_v9, _v6, _v53);
    let _v55 = bitcast<f32>(_v54);
    let _v57 = (p.z * 10000000000.0f);
    let _v58 = bitcast<u32>(i32(_v57));
    let _v59 = f32(bitcast<i32>(_v58));
    let _v60 = u32(_v57);
    let _v61 = f32(_v60);
    return IntegerOutput(_v24, _v25, _v26, _v28, _v33, _v39, _v44, _v51, _v55, _v59, _v61);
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
    let r = integer(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 11u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
    out_data[first + 7u] = bitcast<u32>(r.o7);
    out_data[first + 8u] = bitcast<u32>(r.o8);
    out_data[first + 9u] = bitcast<u32>(r.o9);
    out_data[first + 10u] = bitcast<u32>(r.o10);
}
